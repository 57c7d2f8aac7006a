//! The ranks over MPI (rsmpi, on the system's MPI library: Open MPI or MPICH), for runs
//! started by `mpirun -np N`. An exchange posts every send as a non-blocking request within
//! one scope, then receives each expected message (its size probed), then waits for the
//! sends: no rank waits on a send before its own receives are posted, so no order of ranks
//! deadlocks, and no barrier follows an exchange.

use super::comm::{Comm, Message};
use mpi::collective::SystemOperation;
use mpi::topology::{Communicator, SimpleCommunicator};
use mpi::traits::*;

/// The ranks of an MPI communicator.
pub struct Mpi {
    world: SimpleCommunicator,
}

// SAFETY: the communicator is a handle that MPI lets any thread use, one thread at a time,
// when MPI was initialised at `Threading::Serialized` or above ([`Mpi::initialize`], and
// [`Mpi::new`] checks it); `Mpi` is not `Sync`, so a value is used by one thread at a time.
unsafe impl Send for Mpi {}

impl Mpi {
    /// Initialises MPI for ranks that may move between threads (a run on a thread pool):
    /// at `Threading::Serialized`. The universe finalizes MPI when dropped: keep it for
    /// the run.
    ///
    /// # Errors
    /// MPI initialised already, or at a lower threading level than asked.
    pub fn initialize() -> crate::Result<mpi::environment::Universe> {
        let (universe, level) =
            mpi::initialize_with_threading(mpi::environment::Threading::Serialized)
                .ok_or("MPI was initialised already")?;
        if level < mpi::environment::Threading::Serialized {
            return Err(format!(
                "the MPI library gives threading level {level:?}, below the Serialized \
                 that a run on a thread pool needs"
            )
            .into());
        }
        Ok(universe)
    }

    /// The ranks of `world` (of a universe from [`Mpi::initialize`], which must outlive
    /// it).
    pub fn new(world: SimpleCommunicator) -> Self {
        Self { world }
    }

    fn reduce(&self, x: u64, op: SystemOperation) -> u64 {
        let mut out = 0u64;
        self.world.all_reduce_into(&x, &mut out, op);
        out
    }
}

impl Comm for Mpi {
    fn rank(&self) -> u32 {
        self.world.rank() as u32
    }

    fn size(&self) -> u32 {
        self.world.size() as u32
    }

    fn exchange(&self, send: Vec<Message>, expect: &[(u32, u16)]) -> crate::Result<Vec<Vec<f64>>> {
        let size = self.size();
        if let Some(m) = (send.iter().map(|m| m.0))
            .chain(expect.iter().map(|e| e.0))
            .find(|&r| r >= size)
        {
            return Err(format!("a message to or from rank {m} of {size}").into());
        }
        let world = &self.world;
        Ok(mpi::request::scope(|scope| {
            let sends: Vec<_> = (send.iter())
                .map(|(dest, tag, data)| {
                    world.process_at_rank(*dest as i32).immediate_send_with_tag(
                        scope,
                        &data[..],
                        i32::from(*tag),
                    )
                })
                .collect();
            let got = (expect.iter())
                .map(|&(src, tag)| {
                    world
                        .process_at_rank(src as i32)
                        .receive_vec_with_tag::<f64>(i32::from(tag))
                        .0
                })
                .collect();
            for s in sends {
                s.wait();
            }
            got
        }))
    }

    fn any(&self, x: bool) -> bool {
        self.reduce(u64::from(x), SystemOperation::max()) != 0
    }

    fn sum(&self, x: u64) -> u64 {
        self.reduce(x, SystemOperation::sum())
    }

    fn min(&self, x: u64) -> u64 {
        self.reduce(x, SystemOperation::min())
    }
}
