//! The checkpoint file format: a tag, then length-prefixed little-endian arrays (u64 length,
//! then the values), read back exactly (f64 bit patterns included).

use crate::engine::particles::V3;
use std::io::{Read, Write};

/// Writes arrays.
pub struct Writer<'a, W: Write>(pub &'a mut W);

impl<W: Write> Writer<'_, W> {
    /// A fixed tag (format and version).
    pub fn tag(&mut self, t: &[u8; 8]) -> std::io::Result<()> {
        self.0.write_all(t)
    }
    fn len(&mut self, n: usize) -> std::io::Result<()> {
        self.0.write_all(&(n as u64).to_le_bytes())
    }
    /// Bytes.
    pub fn bytes(&mut self, v: &[u8]) -> std::io::Result<()> {
        self.len(v.len())?;
        self.0.write_all(v)
    }
    /// u32 values.
    pub fn u32s(&mut self, v: &[u32]) -> std::io::Result<()> {
        self.len(v.len())?;
        v.iter()
            .try_for_each(|x| self.0.write_all(&x.to_le_bytes()))
    }
    /// u64 values.
    pub fn u64s(&mut self, v: &[u64]) -> std::io::Result<()> {
        self.len(v.len())?;
        v.iter()
            .try_for_each(|x| self.0.write_all(&x.to_le_bytes()))
    }
    /// f64 values.
    pub fn f64s(&mut self, v: &[f64]) -> std::io::Result<()> {
        self.len(v.len())?;
        v.iter()
            .try_for_each(|x| self.0.write_all(&x.to_le_bytes()))
    }
    /// 3-vectors.
    pub fn v3s(&mut self, v: &[V3]) -> std::io::Result<()> {
        self.len(v.len())?;
        v.iter()
            .flat_map(|x| [x.x, x.y, x.z])
            .try_for_each(|x| self.0.write_all(&x.to_le_bytes()))
    }
}

/// Reads arrays, with messages that say what is wrong.
pub struct Reader<'a, R: Read>(pub &'a mut R);

impl<R: Read> Reader<'_, R> {
    fn exact<const N: usize>(&mut self) -> crate::Result<[u8; N]> {
        let mut b = [0u8; N];
        self.0
            .read_exact(&mut b)
            .map_err(|e| format!("checkpoint is truncated or unreadable: {e}"))?;
        Ok(b)
    }
    /// Checks the tag.
    pub fn tag(&mut self, t: &[u8; 8]) -> crate::Result<()> {
        let got: [u8; 8] = self.exact()?;
        if &got != t {
            return Err(format!(
                "not a checkpoint of this version (tag {:?}, expected {:?})",
                String::from_utf8_lossy(&got),
                String::from_utf8_lossy(t)
            )
            .into());
        }
        Ok(())
    }
    fn len(&mut self) -> crate::Result<usize> {
        let n = u64::from_le_bytes(self.exact()?);
        if n > 1 << 34 {
            return Err(format!("checkpoint: implausible array length {n}").into());
        }
        Ok(n as usize)
    }
    /// Bytes.
    pub fn bytes(&mut self) -> crate::Result<Vec<u8>> {
        let n = self.len()?;
        (0..n).map(|_| self.exact::<1>().map(|b| b[0])).collect()
    }
    /// u32 values.
    pub fn u32s(&mut self) -> crate::Result<Vec<u32>> {
        let n = self.len()?;
        (0..n)
            .map(|_| self.exact().map(u32::from_le_bytes))
            .collect()
    }
    /// A fixed number of u64 values.
    pub fn u64_array<const N: usize>(&mut self) -> crate::Result<[u64; N]> {
        let n = self.len()?;
        if n != N {
            return Err(format!("checkpoint: {n} values where {N} were expected").into());
        }
        let mut out = [0u64; N];
        for x in &mut out {
            *x = u64::from_le_bytes(self.exact()?);
        }
        Ok(out)
    }
    /// f64 values.
    pub fn f64s(&mut self) -> crate::Result<Vec<f64>> {
        let n = self.len()?;
        (0..n)
            .map(|_| self.exact().map(f64::from_le_bytes))
            .collect()
    }
    /// A fixed number of f64 values.
    pub fn f64_array<const N: usize>(&mut self) -> crate::Result<[f64; N]> {
        let v = self.f64s()?;
        v.try_into().map_err(|v: Vec<f64>| {
            format!("checkpoint: {} values where {N} were expected", v.len()).into()
        })
    }
    /// 3-vectors.
    pub fn v3s(&mut self) -> crate::Result<Vec<V3>> {
        let n = self.len()?;
        (0..n)
            .map(|_| {
                let x = f64::from_le_bytes(self.exact()?);
                let y = f64::from_le_bytes(self.exact()?);
                let z = f64::from_le_bytes(self.exact()?);
                Ok(V3::new(x, y, z))
            })
            .collect()
    }
}
