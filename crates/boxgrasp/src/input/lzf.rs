//! LZF decompression (the format of liblzf's `lzf_d.c`, used by PCL's `binary_compressed`).
//!
//! Bounded: the output never grows past the size the caller expects, and every read and
//! back-reference is checked, so a corrupt block is an error, not a panic or a giant allocation.

/// Decompress `input`, which must expand to exactly `expected_len` bytes.
///
/// # Errors
/// A message saying where the data is corrupt.
pub(crate) fn decompress(input: &[u8], expected_len: usize) -> Result<Vec<u8>, String> {
    // Grown as the data expands (LZF at most 88x), not reserved up front from the claim.
    let mut out: Vec<u8> = Vec::with_capacity(expected_len.min(input.len().saturating_mul(4)));
    let mut ip = 0usize;
    while ip < input.len() {
        let ctrl = usize::from(input[ip]);
        ip += 1;
        if ctrl < 32 {
            let len = ctrl + 1;
            if ip + len > input.len() {
                return Err(format!("literal run past the end of the data at byte {ip}"));
            }
            if out.len() + len > expected_len {
                return Err(format!("data expands past the declared {expected_len} bytes"));
            }
            out.extend_from_slice(&input[ip..ip + len]);
            ip += len;
        } else {
            let mut len = ctrl >> 5;
            let mut back = (ctrl & 0x1f) << 8;
            if len == 7 {
                let extra = *input.get(ip).ok_or("back-reference cut off at the end")?;
                len += usize::from(extra);
                ip += 1;
            }
            let low = *input.get(ip).ok_or("back-reference cut off at the end")?;
            ip += 1;
            back += usize::from(low) + 1;
            len += 2;
            if back > out.len() {
                return Err(format!(
                    "back-reference {back} bytes behind, only {} decoded",
                    out.len()
                ));
            }
            if out.len() + len > expected_len {
                return Err(format!("data expands past the declared {expected_len} bytes"));
            }
            let start = out.len() - back;
            for k in 0..len {
                let byte = out[start + k];
                out.push(byte);
            }
        }
    }
    if out.len() != expected_len {
        return Err(format!(
            "data expands to {} bytes, the header declares {expected_len}",
            out.len()
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_literal_run_then_a_back_reference() {
        // A literal run of 3 bytes, then a back-reference copying them again (length 3, offset 3).
        let data = [2, b'a', b'b', b'c', 0b001_00000, 2];
        assert_eq!(decompress(&data, 6).unwrap(), b"abcabc");
    }

    #[test]
    fn corrupt_blocks_are_errors() {
        assert!(decompress(&[5, 1, 2], 6).is_err(), "literal past the end");
        assert!(decompress(&[0b001_00000, 0], 3).is_err(), "reference before the start");
        assert!(decompress(&[0, 7, 0b111_00000], 100).is_err(), "long reference cut off");
        assert!(decompress(&[0, 7], 2).is_err(), "too short output");
        assert!(decompress(&[2, 1, 2, 3], 2).is_err(), "too long output");
    }

    #[test]
    fn long_overlapping_reference() {
        // 'a' then a reference of length 7 + 3 + 2 = 12 at distance 1: thirteen 'a'.
        let out = decompress(&[0, b'a', 0b111_00000, 3, 0], 13).unwrap();
        assert_eq!(out, vec![b'a'; 13]);
    }
}
