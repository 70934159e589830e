//! Whether this process is one of several started by an MPI launcher
//! (`mpirun`, `mpiexec`, Slurm's `srun`), told by the variables that the
//! launchers set for their ranks. A `sabo` built without the `mpi` feature
//! refuses to sweep there: each rank would run the whole sweep into the
//! same folder.

/// Variables that give the number of ranks a launcher started: Open MPI's,
/// the PMI's (MPICH's Hydra, Intel MPI, Slurm with PMI-2), and Slurm's
/// `srun` step's.
pub(crate) const RANK_COUNT_VARIABLES: [&str; 3] = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"];

/// A launch of several ranks.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Launch {
    /// The variable that tells it.
    pub variable: &'static str,
    /// The number of ranks.
    pub ranks: usize,
}

impl Launch {
    /// Why `sabo sweep` without the `mpi` feature does not run here, and
    /// what to do instead.
    #[cfg_attr(
        feature = "mpi",
        allow(
            dead_code,
            reason = "only a build without MPI refuses (and the unit test checks the text)"
        )
    )]
    pub fn refusal(&self) -> String {
        format!(
            "sabo sweep: this process is one of {} ranks of an MPI launch ({}={}), but this sabo was \
             built without MPI, so every rank would run the whole sweep into the same folder. \
             Build it with `cargo build --release --features mpi` (README: Sweeps on a cluster), \
             or run `sabo sweep` without mpirun/srun (`--jobs N` for this machine's cores)",
            self.ranks, self.variable, self.ranks
        )
    }
}

/// The launch of several ranks this process is part of, if any, as told
/// by `var` (the environment: `std::env::var`).
pub(crate) fn launched_ranks_in(var: impl Fn(&str) -> Option<String>) -> Option<Launch> {
    RANK_COUNT_VARIABLES.iter().find_map(|&variable| {
        let ranks = var(variable)?.trim().parse::<usize>().ok()?;
        (ranks > 1).then_some(Launch { variable, ranks })
    })
}

/// The launch of several ranks this process is part of, if any.
pub(crate) fn launched_ranks() -> Option<Launch> {
    launched_ranks_in(|k| std::env::var(k).ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn several_ranks_of_any_launcher_are_a_launch_and_one_rank_is_not() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
        };
        assert_eq!(launched_ranks_in(env(&[])), None);
        assert_eq!(launched_ranks_in(env(&[("OMPI_COMM_WORLD_SIZE", "1")])), None);
        assert_eq!(launched_ranks_in(env(&[("PMI_SIZE", "x")])), None);
        assert_eq!(
            launched_ranks_in(env(&[("PMI_SIZE", "1"), ("SLURM_STEP_NUM_TASKS", "4")])),
            Some(Launch {
                variable: "SLURM_STEP_NUM_TASKS",
                ranks: 4
            })
        );
        let launch = launched_ranks_in(env(&[("OMPI_COMM_WORLD_SIZE", " 2")])).unwrap();
        assert_eq!(launch.ranks, 2);
        assert!(launch.refusal().contains("OMPI_COMM_WORLD_SIZE=2") && launch.refusal().contains("--features mpi"));
    }
}
