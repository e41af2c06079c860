//! NumPy `.npy` files (format version 1.0, <https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html>):
//! the magic `\x93NUMPY`, the version (1, 0), a little-endian u16 header length, an ASCII
//! header — a Python dict literal with `descr`, `fortran_order` and `shape`, padded with
//! spaces and ended by a newline so that the data starts at a multiple of 64 bytes — then the
//! data in C order.

/// The header of a row-major `rows × cols` float32 `.npy` file: the data follow it.
pub fn f32_header(rows: usize, cols: usize) -> Vec<u8> {
    let mut header =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    // 10 bytes of magic, version and length before the header; the newline ends it.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out
}

/// float32 values as little-endian bytes (the data of a `.npy` file, or a slab of its rows).
pub fn f32_data(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A row-major `rows × cols` float32 matrix as a `.npy` file.
#[cfg(test)]
pub fn f32_matrix(rows: usize, cols: usize, values: &[f32]) -> Vec<u8> {
    debug_assert_eq!(values.len(), rows * cols);
    let mut out = f32_header(rows, cols);
    out.extend(f32_data(values));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_data_follows() {
        let b = f32_matrix(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.5]);
        assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
        let len = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + len) % 64, 0);
        let header = std::str::from_utf8(&b[10..10 + len]).unwrap();
        assert!(header.contains("'shape': (2, 3)"), "{header}");
        assert!(header.ends_with('\n'));
        let data = &b[10 + len..];
        assert_eq!(data.len(), 24);
        assert_eq!(f32::from_le_bytes(data[20..24].try_into().unwrap()), 6.5);
    }
}
