//! The length unit of a file: given, fixed by the format, or guessed from the object's size,
//! with sanity checks that catch the wrong choice.

use crate::input::Units;

/// Largest plausible extent of an object in metres: anything larger was millimetres.
pub(crate) const MAX_EXTENT_M: f64 = 3.0;
/// Smallest plausible extent of an object in millimetres: anything smaller was metres.
pub(crate) const MIN_EXTENT_MM: f64 = 5.0;

/// The unit decided for an object and whether it was a guess.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct UnitChoice {
    /// The unit the file's numbers are in.
    pub units: Units,
    /// Whether `units` was guessed from the size (neither the user nor the format said).
    pub guessed: bool,
}

/// Decide the unit for an object whose largest extent is `extent` in file units, from the
/// user's choice (wins), then the format's, then a guess (more than 3 across: millimetres).
///
/// # Errors
/// A message saying what to pass instead, for an object over 3 m across read as metres or under
/// 5 mm across read as millimetres.
pub(crate) fn choose_units(
    extent: f64,
    given: Option<Units>,
    from_format: Option<Units>,
) -> Result<UnitChoice, String> {
    let choice = match (given, from_format) {
        (Some(units), _) => UnitChoice { units, guessed: false },
        (None, Some(units)) => UnitChoice { units, guessed: false },
        (None, None) => UnitChoice {
            units: if extent > MAX_EXTENT_M { Units::Millimetres } else { Units::Metres },
            guessed: true,
        },
    };
    match choice.units {
        Units::Metres if extent > MAX_EXTENT_M => Err(format!(
            "read as metres it is {extent:.3} m across (more than {MAX_EXTENT_M} m): pass --units mm"
        )),
        Units::Millimetres if extent < MIN_EXTENT_MM => Err(format!(
            "read as millimetres it is {extent:.4} mm across (less than {MIN_EXTENT_MM} mm): pass \
             --units m"
        )),
        _ => Ok(choice),
    }
}

impl Units {
    /// Metres per file unit.
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Units::Millimetres => 1e-3,
            Units::Metres => 1.0,
        }
    }

    /// The unit's name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Units::Millimetres => "millimetres",
            Units::Metres => "metres",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_object_is_guessed_millimetres_and_refused_as_metres() {
        let guess = choose_units(231.0, None, None).unwrap();
        assert_eq!((guess.units, guess.guessed), (Units::Millimetres, true));
        assert!(choose_units(231.0, Some(Units::Metres), None).is_err());
    }
}
