//! NPZ files as `numpy.load` reads them: a zip of `.npy` arrays (NumPy's format 1.0: magic,
//! a header dict padded to 64 bytes, then the data in C order), stored uncompressed. Written
//! here rather than with `ndarray-npy`, which would bring `ndarray` and a zip crate to the
//! core library for a few hundred lines of format. The zip's times are fixed (1980-01-01), so
//! the same arrays give the same bytes.

use crate::error::{Error, Result};

/// An array's values, in C order.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum NpyData {
    /// `<f8`.
    F64(Vec<f64>),
    /// `<i8`.
    I64(Vec<i64>),
    /// `|b1`.
    Bool(Vec<bool>),
    /// `<Un`: fixed-width UTF-32, `n` the longest string's length in characters.
    Unicode(Vec<String>),
}

impl NpyData {
    fn len(&self) -> usize {
        match self {
            NpyData::F64(v) => v.len(),
            NpyData::I64(v) => v.len(),
            NpyData::Bool(v) => v.len(),
            NpyData::Unicode(v) => v.len(),
        }
    }
}

/// One named array of an NPZ file.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NpyArray {
    /// Its key in `numpy.load(...)` (the zip holds `NAME.npy`).
    pub name: String,
    pub shape: Vec<usize>,
    pub data: NpyData,
}

/// The `.npy` file of `array`.
///
/// # Errors
/// The shape does not hold the data's count.
pub(crate) fn npy_bytes(array: &NpyArray) -> Result<Vec<u8>> {
    let count: usize = array.shape.iter().product();
    if count != array.data.len() {
        return Err(Error::Parameter {
            name: "npy shape",
            message: format!(
                "array {} has {} values for the shape {:?}",
                array.name,
                array.data.len(),
                array.shape
            ),
        });
    }
    let width = match &array.data {
        NpyData::Unicode(v) => v.iter().map(|s| s.chars().count()).max().unwrap_or(0).max(1),
        _ => 0,
    };
    let descr = match &array.data {
        NpyData::F64(_) => "<f8".to_string(),
        NpyData::I64(_) => "<i8".to_string(),
        NpyData::Bool(_) => "|b1".to_string(),
        NpyData::Unicode(_) => format!("<U{width}"),
    };
    let shape = match array.shape.as_slice() {
        [n] => format!("({n},)"),
        dims => format!("({})", dims.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")),
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6), version (2), header length (2), the header ending in '\n': a multiple of 64.
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + count * 8);
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    match &array.data {
        NpyData::F64(v) => v.iter().for_each(|x| bytes.extend_from_slice(&x.to_le_bytes())),
        NpyData::I64(v) => v.iter().for_each(|x| bytes.extend_from_slice(&x.to_le_bytes())),
        NpyData::Bool(v) => bytes.extend(v.iter().map(|&b| u8::from(b))),
        NpyData::Unicode(v) => {
            for s in v {
                let n = s.chars().count();
                s.chars().for_each(|c| bytes.extend_from_slice(&u32::from(c).to_le_bytes()));
                bytes.extend(std::iter::repeat_n(0u8, 4 * (width - n)));
            }
        }
    }
    Ok(bytes)
}

/// The NPZ file of `arrays`: a zip, entries stored (not compressed), in the given order.
///
/// # Errors
/// An array whose shape does not hold its data, or a file past the plain zip's limits (4 GiB,
/// 65535 arrays): split the dataset.
pub(crate) fn npz_bytes(arrays: &[NpyArray]) -> Result<Vec<u8>> {
    let too_large = || Error::Parameter {
        name: "npz",
        message: "the arrays pass 4 GiB, the most a plain zip holds: merge fewer objects into \
                  one file (or use the JSON Lines file)"
            .into(),
    };
    // MS-DOS time 00:00:00 and date 1980-01-01.
    const TIME: u16 = 0;
    const DATE: u16 = 0x21;
    let mut out = Vec::new();
    let mut central = Vec::new();
    if arrays.len() > usize::from(u16::MAX) {
        return Err(too_large());
    }
    for array in arrays {
        let data = npy_bytes(array)?;
        let name = format!("{}.npy", array.name);
        let crc = crc32(&data);
        let size = u32::try_from(data.len()).map_err(|_| too_large())?;
        let offset = u32::try_from(out.len()).map_err(|_| too_large())?;
        let name_len = name.len() as u16;
        // Local file header.
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        for v in [20u16, 0, 0, TIME, DATE] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in [crc, size, size] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        for v in [name_len, 0] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&data);
        // Its central directory record.
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        for v in [20u16, 20, 0, 0, TIME, DATE] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        for v in [crc, size, size] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        for v in [name_len, 0, 0, 0, 0] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        central.extend_from_slice(&0u32.to_le_bytes());
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name.as_bytes());
    }
    let central_offset = u32::try_from(out.len()).map_err(|_| too_large())?;
    let central_size = u32::try_from(central.len()).map_err(|_| too_large())?;
    out.extend_from_slice(&central);
    u32::try_from(out.len() + 22).map_err(|_| too_large())?;
    // End of central directory.
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    let entries = arrays.len() as u16;
    for v in [0u16, 0, entries, entries] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&central_size.to_le_bytes());
    out.extend_from_slice(&central_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    Ok(out)
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as zip files check their entries.
pub(crate) fn crc32(bytes: &[u8]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut table = [0u32; 256];
        for (n, entry) in table.iter_mut().enumerate() {
            let mut c = n as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
            }
            *entry = c;
        }
        table
    });
    !bytes.iter().fold(!0u32, |c, &b| table[((c ^ u32::from(b)) & 0xff) as usize] ^ (c >> 8))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u16_at(b: &[u8], at: usize) -> usize {
        usize::from(u16::from_le_bytes([b[at], b[at + 1]]))
    }

    fn u32_at(b: &[u8], at: usize) -> usize {
        u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize
    }

    #[test]
    fn an_array_is_magic_a_padded_header_then_its_data() {
        let a = NpyArray { name: "x".into(), shape: vec![2], data: NpyData::I64(vec![1, 2]) };
        let bytes = npy_bytes(&a).unwrap();
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        // A 128-byte header (magic, version, length, the dict padded to 64 bytes), then 2 x 8 bytes.
        assert_eq!(bytes.len(), 128 + 16);
        // The CRC-32 check value.
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
    }

    #[test]
    fn headers_are_numpy_format_1_padded_to_64_bytes() {
        let cases = [
            (
                vec![0, 4, 4],
                NpyData::F64(vec![]),
                "{'descr': '<f8', 'fortran_order': False, 'shape': (0, 4, 4), }",
            ),
            (
                vec![3],
                NpyData::Bool(vec![true, false, true]),
                "{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }",
            ),
            (
                vec![2],
                NpyData::Unicode(vec!["mug".into(), "ü".into()]),
                "{'descr': '<U3', 'fortran_order': False, 'shape': (2,), }",
            ),
        ];
        for (shape, data, dict) in cases {
            let bytes = npy_bytes(&NpyArray { name: "a".into(), shape, data }).unwrap();
            let header_len = u16_at(&bytes, 8);
            assert_eq!((10 + header_len) % 64, 0);
            let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
            assert!(header.starts_with(dict) && header.ends_with('\n'), "{header:?}");
            assert!(header[dict.len()..header.len() - 1].bytes().all(|b| b == b' '));
        }
        let u = npy_bytes(&NpyArray {
            name: "u".into(),
            shape: vec![2],
            data: NpyData::Unicode(vec!["ab".into(), "ü".into()]),
        })
        .unwrap();
        // Two characters of UTF-32 each, the shorter padded with zeros, after the header.
        let data = 10 + u16_at(&u, 8);
        assert_eq!(&u[data..], &[97, 0, 0, 0, 98, 0, 0, 0, 0xfc, 0, 0, 0, 0, 0, 0, 0]);
        let bad = NpyArray { name: "b".into(), shape: vec![2, 2], data: NpyData::I64(vec![1]) };
        assert!(npy_bytes(&bad).is_err());
    }

    #[test]
    fn the_zip_directory_lists_every_array_at_its_offset_with_its_crc() {
        let arrays = vec![
            NpyArray { name: "x".into(), shape: vec![2], data: NpyData::F64(vec![1.5, -2.0]) },
            NpyArray { name: "ok".into(), shape: vec![1], data: NpyData::Bool(vec![true]) },
        ];
        let zip = npz_bytes(&arrays).unwrap();
        assert_eq!(zip, npz_bytes(&arrays).unwrap());
        let end = zip.len() - 22;
        assert_eq!(u32_at(&zip, end), 0x0605_4b50);
        assert_eq!((u16_at(&zip, end + 8), u16_at(&zip, end + 10)), (2, 2));
        let (size, mut at) = (u32_at(&zip, end + 12), u32_at(&zip, end + 16));
        assert_eq!(at + size, end);
        for array in &arrays {
            assert_eq!(u32_at(&zip, at), 0x0201_4b50);
            let name_len = u16_at(&zip, at + 28);
            let name = std::str::from_utf8(&zip[at + 46..at + 46 + name_len]).unwrap();
            assert_eq!(name, format!("{}.npy", array.name));
            let (crc, stored) = (u32_at(&zip, at + 16), u32_at(&zip, at + 20));
            let local = u32_at(&zip, at + 42);
            assert_eq!(u32_at(&zip, local), 0x0403_4b50);
            assert_eq!(u16_at(&zip, local + 8), 0, "stored, not compressed");
            let data_at = local + 30 + u16_at(&zip, local + 26);
            let data = &zip[data_at..data_at + stored];
            assert_eq!(data, npy_bytes(array).unwrap().as_slice());
            assert_eq!(crc as u32, crc32(data));
            at += 46 + name_len;
        }
    }
}
