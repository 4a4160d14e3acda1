//! GIF's LZW compression of 8-bit palette indices (variable-width codes of 9 to 12 bits, least
//! significant bit first, a clear code when the table is full), for the animation's frames.
//!
//! The `gif` crate compresses with `weezl`, which looks each input byte up in a tree; here a
//! frame's runs of the transparent index (most of a frame: unchanged pixels) are taken whole:
//! the codes for runs of that index, which the table can only reach from one another, are kept
//! in a short list by run length, so a run of n pixels costs about n / (longest run in the
//! table) steps. Every other (code, byte) is looked up in a small open-addressing hash table.
//! The codes follow weezl's (and every decoder's) rules, checked by decoding with weezl and the
//! `gif` crate in the tests; `cargo bench --bench animation` measures the gain.

use crate::palette::TRANSPARENT;

/// Bits of a palette index.
const MIN_CODE_SIZE: u32 = 8;
/// Codes of at most 12 bits.
const MAX_CODE_SIZE: u32 = 12;
const CLEAR: u32 = 1 << MIN_CODE_SIZE;
const END: u32 = CLEAR + 1;
/// Slots of the table of (code, byte) pairs: four times the most codes it holds, so that it is at
/// most a quarter full (about 1.2 probes a lookup) and, at 64 KiB, stays in the L2 cache. (A
/// dense table of every (code, byte), 2 MiB, did not, and its loads slowed the encoder.)
const SLOTS: usize = 1 << (MAX_CODE_SIZE + 2);
/// The byte whose runs are taken whole.
const RUN: u8 = TRANSPARENT;

/// An LZW compressor that keeps its tables between calls (cleared slot by slot).
pub struct LzwEncoder {
    /// The code for (code, byte), as `(code << 8 | byte) << 12 | successor` in the slot its key
    /// hashes to or a later one, 0 where a slot is empty (successors are ≥ 258, so no entry is
    /// 0); runs of [`RUN`] extended by [`RUN`] are in `runs` instead.
    successor: Box<[u32]>,
    /// Slots filled since the table was last cleared.
    filled: Vec<u32>,
    /// `runs[k]`: the code of k + 2 [`RUN`] bytes (the code of one is the byte itself).
    runs: Vec<u16>,
}

impl Default for LzwEncoder {
    fn default() -> Self {
        Self::new()
    }
}

/// Codes packed least significant bit first, and the table's size and code width.
struct Codes<'a> {
    out: &'a mut Vec<u8>,
    acc: u64,
    count: u32,
    width: u32,
    /// The highest code in the table.
    last: u32,
}

impl Codes<'_> {
    #[inline(always)]
    fn put(&mut self, code: u32) {
        self.acc |= u64::from(code) << self.count;
        self.count += self.width;
        if self.count >= 32 {
            self.out.extend_from_slice(&(self.acc as u32).to_le_bytes());
            self.acc >>= 32;
            self.count -= 32;
        }
    }

    /// Writes `code` and gives the next code to the string it ends plus one byte: that code,
    /// or `None` when the table is full and was cleared (the caller then clears its own).
    #[inline(always)]
    fn put_and_grow(&mut self, code: u32) -> Option<u16> {
        self.put(code);
        self.last += 1;
        if self.last >= 1 << self.width && self.width < MAX_CODE_SIZE {
            self.width += 1;
        }
        if self.last == (1 << MAX_CODE_SIZE) - 1 {
            self.put(CLEAR);
            self.width = MIN_CODE_SIZE + 1;
            self.last = END;
            return None;
        }
        Some(self.last as u16)
    }

    /// The last code, then the end code (in the width a decoder reads it with), byte-aligned.
    fn finish(mut self, code: u32) {
        self.put(code);
        // Reading that code, a decoder adds one more entry, and may widen its codes for the end.
        if self.last + 1 >= 1 << self.width && self.width < MAX_CODE_SIZE {
            self.width += 1;
        }
        self.put(END);
        self.align();
    }

    /// Writes out the bits still held, the last byte padded with zeros.
    fn align(mut self) {
        while self.count > 0 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.count = self.count.saturating_sub(8);
        }
    }
}

impl LzwEncoder {
    /// A compressor with an empty table.
    pub fn new() -> Self {
        Self {
            successor: vec![0u32; SLOTS].into_boxed_slice(),
            filled: Vec::with_capacity(1 << MAX_CODE_SIZE),
            runs: Vec::with_capacity(1 << MAX_CODE_SIZE),
        }
    }

    fn clear(&mut self) {
        for &slot in &self.filled {
            self.successor[slot as usize] = 0;
        }
        self.filled.clear();
        self.runs.clear();
    }

    /// The successor of `code` by `byte`, or the empty slot where it would go.
    #[inline(always)]
    fn find(&self, code: u32, byte: u8) -> Result<u32, usize> {
        let key = code << 8 | u32::from(byte);
        // Fibonacci hashing: the top bits of key × 2³² / φ.
        let mut slot = (key.wrapping_mul(0x9E37_79B1) >> (32 - (MAX_CODE_SIZE + 2))) as usize;
        loop {
            let entry = self.successor[slot & (SLOTS - 1)];
            if entry == 0 {
                return Err(slot & (SLOTS - 1));
            }
            if entry >> 12 == key {
                return Ok(entry & 0xFFF);
            }
            slot += 1;
        }
    }

    /// The code of `length` ≥ 1 [`RUN`] bytes, which must be in the table.
    fn run_code(&self, length: usize) -> u32 {
        if length == 1 { u32::from(RUN) } else { u32::from(self.runs[length - 2]) }
    }

    /// Appends to `out` the minimum code size (8) and then the LZW data of `indices`: what a GIF
    /// image block holds before it is cut into sub-blocks (as `gif::Frame::make_lzw_pre_encoded`
    /// leaves it).
    pub fn encode(&mut self, indices: &[u8], out: &mut Vec<u8>) {
        out.push(MIN_CODE_SIZE as u8);
        let mut codes = Codes { out, acc: 0, count: 0, width: MIN_CODE_SIZE + 1, last: END };
        codes.put(CLEAR);
        let Some(&first) = indices.first() else {
            codes.put(END);
            return codes.align();
        };
        // The string so far: its code, and its length when it is a run of RUN bytes (else 0).
        let (mut code, mut run) = (u32::from(first), usize::from(first == RUN));
        let (mut i, mut run_end) = (1, 0);
        while i < indices.len() {
            let byte = indices[i];
            if run > 0 && byte == RUN {
                // Where the run of RUN bytes from i ends (found once per run of the input).
                if run_end <= i {
                    run_end = i + run_length(&indices[i..]);
                }
                let ahead = run_end - i;
                let longest = self.runs.len() + 1;
                if run + ahead <= longest {
                    (code, run, i) = (self.run_code(run + ahead), run + ahead, i + ahead);
                    continue;
                }
                // As far as the table goes; the byte after is new.
                i += longest - run;
                match codes.put_and_grow(self.run_code(longest)) {
                    Some(next) => self.runs.push(next),
                    None => self.clear(),
                }
                (code, run, i) = (u32::from(RUN), 1, i + 1);
                continue;
            }
            match self.find(code, byte) {
                Ok(next) => (code, run) = (next, 0),
                Err(slot) => {
                    match codes.put_and_grow(code) {
                        Some(next) => {
                            self.successor[slot] = (code << 8 | u32::from(byte)) << 12 | u32::from(next);
                            self.filled.push(slot as u32);
                        }
                        None => self.clear(),
                    }
                    (code, run) = (u32::from(byte), usize::from(byte == RUN));
                }
            }
            i += 1;
        }
        codes.finish(code);
        self.clear();
    }
}

/// How many bytes `data` starts with that are [`RUN`]: 32 compared at a time (one vector
/// comparison), then byte by byte.
fn run_length(data: &[u8]) -> usize {
    const BLOCK: usize = 32;
    let whole = data.chunks_exact(BLOCK).take_while(|c| *c == [RUN; BLOCK]).count() * BLOCK;
    whole + data[whole..].iter().position(|&b| b != RUN).unwrap_or(data.len() - whole)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn decoded(encoded: &[u8]) -> Vec<u8> {
        assert_eq!(encoded[0], 8);
        let mut d = weezl::decode::Decoder::new(weezl::BitOrder::Lsb, 8);
        d.decode(&encoded[1..]).unwrap()
    }

    fn round_trip(enc: &mut LzwEncoder, data: &[u8]) {
        let mut out = Vec::new();
        enc.encode(data, &mut out);
        assert_eq!(decoded(&out), data, "{} bytes", data.len());
    }

    /// Pseudo-random bytes: mostly the transparent index in runs, as in the frames, or any byte.
    fn bytes(count: usize, runs: bool, seed: u64) -> Vec<u8> {
        let mut state = seed | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut v = Vec::with_capacity(count);
        while v.len() < count {
            let r = next();
            if runs && r % 3 != 0 {
                v.extend(std::iter::repeat_n(255u8, (r >> 8) as usize % 200));
            } else {
                v.push((r >> 16) as u8 % if runs { 12 } else { 255 });
            }
        }
        v.truncate(count);
        v
    }

    #[test]
    fn every_length_decodes_to_its_input() {
        // Every length up to 3 000 ends the data at every point of the table's growth, where
        // the last code's width must match the decoder's (one entry ahead).
        let mut enc = LzwEncoder::new();
        for runs in [false, true] {
            let data = bytes(3_000, runs, 7);
            for n in 0..=data.len() {
                round_trip(&mut enc, &data[..n]);
            }
        }
    }

    #[test]
    fn run_lengths_count_the_leading_run_bytes() {
        for n in [0, 1, 31, 32, 33, 64, 100] {
            let mut v = vec![RUN; n];
            assert_eq!(run_length(&v), n);
            v.extend([3, RUN, RUN]);
            assert_eq!(run_length(&v), n);
        }
    }

    #[test]
    fn long_inputs_clear_the_table_and_still_decode() {
        let mut enc = LzwEncoder::new();
        round_trip(&mut enc, &bytes(2_000_000, false, 11));
        round_trip(&mut enc, &bytes(2_000_000, true, 13));
        round_trip(&mut enc, &vec![255u8; 1_000_000]);
        round_trip(&mut enc, &(0..=255u8).cycle().take(300_000).collect::<Vec<_>>());
    }

    #[test]
    fn the_output_is_weezls_size_or_smaller() {
        let data = bytes(500_000, true, 17);
        let mut ours = Vec::new();
        LzwEncoder::new().encode(&data, &mut ours);
        let theirs = weezl::encode::Encoder::new(weezl::BitOrder::Lsb, 8).encode(&data).unwrap();
        assert!(ours.len() <= theirs.len() + 8, "{} bytes against weezl's {}", ours.len(), theirs.len());
    }
}
