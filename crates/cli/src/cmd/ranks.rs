//! The MPI ranks a command runs on when `mpirun` started it (a build with the `mpi`
//! feature); a build without it refuses to run under `mpirun` with more than one process,
//! rather than run the same job twice into the same folder.

use anyhow::Result;
use dem::engine::ranks::comm::Comm;

/// The ranks of this run, as this one sees them.
pub struct Ranks {
    #[cfg(feature = "mpi")]
    universe: mpi::environment::Universe,
    /// Without MPI there are no ranks: no value of this type exists.
    #[cfg(not(feature = "mpi"))]
    none: std::convert::Infallible,
    rank: u32,
}

/// The process count `mpirun` (Open MPI's or MPICH's) started this one among, if any.
fn launched_among() -> Option<u32> {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"]
        .iter()
        .find_map(|v| std::env::var(v).ok()?.parse().ok())
}

impl Ranks {
    /// The ranks this process was started among, when more than one (`None`: one process).
    ///
    /// # Errors
    /// Started by `mpirun` among several processes by a build without MPI.
    pub fn start() -> Result<Option<Self>> {
        let Some(n) = launched_among().filter(|&n| n > 1) else {
            return Ok(None);
        };
        Self::with_mpi(n)
    }

    #[cfg(not(feature = "mpi"))]
    fn with_mpi(n: u32) -> Result<Option<Self>> {
        anyhow::bail!(
            "started by mpirun among {n} processes, but this meniscus was built without MPI: \
             build it with `cargo build --release -p meniscus --features mpi` (README, \"Many \
             machines\")"
        )
    }

    #[cfg(feature = "mpi")]
    fn with_mpi(_: u32) -> Result<Option<Self>> {
        use mpi::topology::Communicator;
        let universe = dem::engine::ranks::mpi::Mpi::initialize().map_err(anyhow::Error::msg)?;
        let world = universe.world();
        let (rank, size) = (world.rank() as u32, world.size());
        Ok((size > 1).then_some(Self { universe, rank }))
    }

    /// Whether this is rank 0.
    pub fn first(&self) -> bool {
        self.rank == 0
    }

    /// The ranks, for the engine (a communicator of their own).
    pub fn comm(&self) -> Box<dyn Comm + Send> {
        #[cfg(feature = "mpi")]
        {
            use mpi::topology::Communicator;
            Box::new(dem::engine::ranks::mpi::Mpi::new(
                self.universe.world().duplicate(),
            ))
        }
        #[cfg(not(feature = "mpi"))]
        match self.none {}
    }

    /// Waits until every rank is here.
    pub fn barrier(&self) {
        self.comm().any(false);
    }
}
