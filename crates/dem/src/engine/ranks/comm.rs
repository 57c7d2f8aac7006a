//! What the ranks say to each other: point-to-point messages of `f64`s exchanged all at once
//! (every send posted before any receive waits, so no order of ranks can deadlock), and the
//! few global reductions a step needs. One rank alone ([`Alone`]) sends to itself; MPI
//! ([`super::mpi::Mpi`], with the `mpi` feature) carries the rest.

/// A message: its destination (or source) rank, a tag that tells it from the rank's other
/// messages of the same exchange, and its numbers (ids and counts as exact integers).
pub type Message = (u32, u16, Vec<f64>);

/// The ranks of a run, as seen from one of them.
pub trait Comm {
    /// This rank, in 0..size.
    fn rank(&self) -> u32;

    /// The number of ranks.
    fn size(&self) -> u32;

    /// Sends every message of `send` (destination, tag, numbers) and returns, in the order of
    /// `expect` (source, tag), the numbers of the message each source sends this rank with
    /// that tag in this exchange (each exactly one).
    ///
    /// # Errors
    /// A message that does not arrive, or the transport's failure.
    fn exchange(&self, send: Vec<Message>, expect: &[(u32, u16)]) -> crate::Result<Vec<Vec<f64>>>;

    /// Whether `x` holds on any rank.
    fn any(&self, x: bool) -> bool;

    /// The sum of `x` over the ranks, the same on every rank (summed in rank order).
    fn sum(&self, x: u64) -> u64;

    /// The smallest `x` over the ranks.
    fn min(&self, x: u64) -> u64;
}

impl Comm for Box<dyn Comm + Send> {
    fn rank(&self) -> u32 {
        (**self).rank()
    }

    fn size(&self) -> u32 {
        (**self).size()
    }

    fn exchange(&self, send: Vec<Message>, expect: &[(u32, u16)]) -> crate::Result<Vec<Vec<f64>>> {
        (**self).exchange(send, expect)
    }

    fn any(&self, x: bool) -> bool {
        (**self).any(x)
    }

    fn sum(&self, x: u64) -> u64 {
        (**self).sum(x)
    }

    fn min(&self, x: u64) -> u64 {
        (**self).min(x)
    }
}

/// A single rank: its messages go to itself.
#[derive(Debug, Clone, Copy, Default)]
pub struct Alone;

impl Comm for Alone {
    fn rank(&self) -> u32 {
        0
    }

    fn size(&self) -> u32 {
        1
    }

    fn exchange(
        &self,
        mut send: Vec<Message>,
        expect: &[(u32, u16)],
    ) -> crate::Result<Vec<Vec<f64>>> {
        (expect.iter())
            .map(|&(src, tag)| {
                let k = send.iter().position(|m| m.0 == 0 && m.1 == tag);
                match (src, k) {
                    (0, Some(k)) => Ok(std::mem::take(&mut send[k].2)),
                    _ => Err(format!(
                        "a single rank expects a message from rank {src} with tag {tag}: \
                         it has none"
                    )
                    .into()),
                }
            })
            .collect()
    }

    fn any(&self, x: bool) -> bool {
        x
    }

    fn sum(&self, x: u64) -> u64 {
        x
    }

    fn min(&self, x: u64) -> u64 {
        x
    }
}
