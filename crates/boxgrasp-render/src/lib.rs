//! Figures (PNG, SVG) and 3D scenes (glTF binary) of objects, boxes and hand poses (issue 6).
