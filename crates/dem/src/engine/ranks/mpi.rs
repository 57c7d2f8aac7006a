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

impl Mpi {
    /// The ranks of `world` (usually `universe.world()`; the universe, which finalizes MPI
    /// when dropped, must outlive it).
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
