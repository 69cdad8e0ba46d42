//! A 128-bit digest of text, written into like a string (`write!(digest, "{x:?}")`), so a
//! long text is hashed as it is formatted and never held whole: two 64-bit hashes, FNV-1a
//! and a multiply-rotate hash with the golden-ratio constant. For naming and recognising
//! files made from the same inputs (the contact-table cache, an ensemble's results), not for
//! security.

/// The digest of everything written into it so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextDigest(u64, u64);

impl TextDigest {
    pub fn new() -> TextDigest {
        TextDigest(0xcbf2_9ce4_8422_2325, 0x243f_6a88_85a3_08d3)
    }

    /// The digest of `text`.
    pub fn of(text: &str) -> TextDigest {
        let mut d = TextDigest::new();
        std::fmt::Write::write_str(&mut d, text).expect("a digest takes any text");
        d
    }

    /// The 128 bits as 32 hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}{:016x}", self.0, self.1)
    }

    /// The two hashes folded to 64 bits (a short file name).
    pub fn short(&self) -> u64 {
        self.0 ^ self.1.rotate_left(32)
    }
}

impl Default for TextDigest {
    fn default() -> TextDigest {
        TextDigest::new()
    }
}

impl std::fmt::Write for TextDigest {
    fn write_str(&mut self, text: &str) -> std::fmt::Result {
        for &b in text.as_bytes() {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
            self.1 = (self.1 ^ b as u64)
                .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                .rotate_left(27);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write;

    #[test]
    fn written_in_pieces_or_whole_the_digest_is_the_same_and_tells_texts_apart() {
        let mut pieces = TextDigest::new();
        let key = "gauge";
        write!(pieces, "{key}-{:?}", 1.435).unwrap();
        assert_eq!(pieces, TextDigest::of("gauge-1.435"));
        assert_ne!(pieces, TextDigest::of("gauge-1.436"));
        // FNV-1a 64 of "a" (published test vector) is the first half.
        assert_eq!(&TextDigest::of("a").hex()[..16], "af63dc4c8601ec8c");
    }
}
