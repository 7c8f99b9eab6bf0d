//! A minimal ZIP writer: stored (uncompressed) entries with CRC-32, fixed timestamps, so the
//! same files give the same archive byte for byte. Enough for an FMU, which is a ZIP file.

/// CRC-32 (IEEE 802.3, reflected, as ZIP uses).
pub fn crc32(data: &[u8]) -> u32 {
    let mut table = [0u32; 256];
    for (i, t) in table.iter_mut().enumerate() {
        let mut c = i as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
        *t = c;
    }
    let mut crc = !0u32;
    for &b in data {
        crc = table[((crc ^ u32::from(b)) & 0xff) as usize] ^ (crc >> 8);
    }
    !crc
}

/// Why an archive cannot be written.
#[derive(Debug, PartialEq, Eq)]
pub enum ZipError {
    /// An entry or the archive is beyond the 4 GiB / 65 535-entry limits of plain ZIP.
    TooLarge(String),
}

/// An archive built in memory.
#[derive(Default)]
pub struct Zip {
    out: Vec<u8>,
    central: Vec<u8>,
    entries: u16,
}

fn u16le(v: &mut Vec<u8>, x: u16) {
    v.extend_from_slice(&x.to_le_bytes());
}

fn u32le(v: &mut Vec<u8>, x: u32) {
    v.extend_from_slice(&x.to_le_bytes());
}

/// DOS date of 1980-01-01 (the earliest), time 00:00.
const DOS_DATE: u16 = (1 << 5) | 1;

impl Zip {
    /// An empty archive.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a file at `name` (forward slashes).
    pub fn add(&mut self, name: &str, data: &[u8]) -> Result<(), ZipError> {
        let too_large = || ZipError::TooLarge(name.to_string());
        let size = u32::try_from(data.len()).map_err(|_| too_large())?;
        let offset = u32::try_from(self.out.len()).map_err(|_| too_large())?;
        let name_len = u16::try_from(name.len()).map_err(|_| too_large())?;
        self.entries = self.entries.checked_add(1).ok_or_else(too_large)?;
        let crc = crc32(data);
        // Local file header.
        let o = &mut self.out;
        u32le(o, 0x0403_4b50);
        u16le(o, 20); // version needed: 2.0
        u16le(o, 1 << 11); // flags: names are UTF-8
        u16le(o, 0); // stored
        u16le(o, 0); // time
        u16le(o, DOS_DATE);
        u32le(o, crc);
        u32le(o, size);
        u32le(o, size);
        u16le(o, name_len);
        u16le(o, 0); // extra
        o.extend_from_slice(name.as_bytes());
        o.extend_from_slice(data);
        // Central directory entry.
        let c = &mut self.central;
        u32le(c, 0x0201_4b50);
        u16le(c, (3 << 8) | 20); // made by: Unix, 2.0
        u16le(c, 20);
        u16le(c, 1 << 11);
        u16le(c, 0);
        u16le(c, 0);
        u16le(c, DOS_DATE);
        u32le(c, crc);
        u32le(c, size);
        u32le(c, size);
        u16le(c, name_len);
        u16le(c, 0); // extra
        u16le(c, 0); // comment
        u16le(c, 0); // disk
        u16le(c, 0); // internal attributes
        u32le(c, 0o100644 << 16); // external: a regular file, rw-r--r--
        u32le(c, offset);
        c.extend_from_slice(name.as_bytes());
        Ok(())
    }

    /// The finished archive.
    pub fn finish(mut self) -> Result<Vec<u8>, ZipError> {
        let too_large = || ZipError::TooLarge("the archive".into());
        let cd_offset = u32::try_from(self.out.len()).map_err(|_| too_large())?;
        let cd_size = u32::try_from(self.central.len()).map_err(|_| too_large())?;
        self.out.extend_from_slice(&self.central);
        let o = &mut self.out;
        u32le(o, 0x0605_4b50);
        u16le(o, 0);
        u16le(o, 0);
        u16le(o, self.entries);
        u16le(o, self.entries);
        u32le(o, cd_size);
        u32le(o, cd_offset);
        u16le(o, 0);
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_of_the_check_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    fn archive_layout_is_deterministic_and_readable() {
        let mut z = Zip::new();
        z.add("a.txt", b"hello").unwrap();
        z.add("dir/b.bin", &[0u8, 1, 2]).unwrap();
        let bytes = z.finish().unwrap();
        let mut z2 = Zip::new();
        z2.add("a.txt", b"hello").unwrap();
        z2.add("dir/b.bin", &[0u8, 1, 2]).unwrap();
        assert_eq!(bytes, z2.finish().unwrap());
        // The end record names two entries and points at the central directory.
        let end = &bytes[bytes.len() - 22..];
        assert_eq!(&end[..4], &[0x50, 0x4b, 0x05, 0x06]);
        assert_eq!(u16::from_le_bytes([end[10], end[11]]), 2);
        let cd = u32::from_le_bytes([end[16], end[17], end[18], end[19]]) as usize;
        assert_eq!(&bytes[cd..cd + 4], &[0x50, 0x4b, 0x01, 0x02]);
        // The first entry's data follows its 30-byte header and name.
        assert_eq!(&bytes[30 + 5..30 + 10], b"hello");
    }
}
