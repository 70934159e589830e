//! `mpirun -np K sabo sweep SWEEP`: the sweep's variants spread over K MPI
//! ranks (feature `mpi`, rsmpi over the system MPI), with dynamic load
//! balancing. Rank 0 plans the sweep and prepares every variant's folder
//! ([`sweep::plan`]), then hands the variants out one at a time from the
//! same [`Board`] as a local sweep: to the other ranks as they ask for
//! work, and to one worker thread of its own, so that with `-np 2` both
//! ranks run variants. Each variant's folder is written by the one rank
//! that runs it; rank 0 writes the aggregate and the report at the end
//! with the local sweep's own [`sweep::finish`]. The other ranks need only
//! see the results folder (a shared filesystem, same path): they get each
//! variant's folder from rank 0 and run its scenario file there.
//!
//! Under one rank (`mpirun -np 1`, or no launcher at all) this is the
//! local sweep with `--jobs N`.

use std::path::PathBuf;
use std::time::Duration;

use mpi::Threading;
use mpi::point_to_point::MatchedReceiveVec;
use mpi::topology::SimpleCommunicator;
use mpi::traits::{Communicator, Destination, Source};
use sabo_scenario::loads::LoadRegistry;
use serde::{Deserialize, Serialize};

use crate::cli::SweepArgs;
use crate::exit;
use crate::sweep::{self, Board, Outcome};

/// The tag of a worker rank's message to rank 0: its last variant's
/// outcome and a request for the next.
const REQUEST: i32 = 1;
/// The tag of rank 0's answer: a variant to run, or stop.
const ASSIGN: i32 = 2;
/// How long rank 0 sleeps between looks for requests when none came (its
/// own worker thread runs meanwhile; a worker rank waits at most this
/// long for its next variant, against minutes a run).
const POLL: Duration = Duration::from_millis(5);

/// A worker rank's message to rank 0.
#[derive(Debug, Serialize, Deserialize)]
struct Request {
    /// The variant it ran last and how it went (`None` at the start).
    done: Option<(usize, Outcome)>,
}

/// Rank 0's answer.
#[derive(Debug, Serialize, Deserialize)]
enum Assignment {
    /// Run the variant `variant`, whose folder (with its scenario file) is
    /// `dir` (absolute).
    Run {
        /// The variant's index.
        variant: usize,
        /// Its folder.
        dir: PathBuf,
    },
    /// No more variants: exit.
    Stop,
}

/// `sabo sweep` under MPI: initialises MPI; rank 0 plans, dispatches and
/// aggregates, the others run what it hands them. Returns the exit code's
/// result (the other ranks' is 0 unless they could not talk to rank 0).
pub fn sweep(args: &SweepArgs, registry: &LoadRegistry) -> Result<u8, (u8, String)> {
    let Some((universe, threading)) = mpi::initialize_with_threading(Threading::Funneled) else {
        return Err((exit::RUNTIME, "sabo sweep: MPI was initialised already".into()));
    };
    let world = universe.world();
    let size = world.size();
    if size == 1 {
        if let Some(launch) = crate::mpi_launch::launched_ranks() {
            // Started as one of K ranks, yet alone in its MPI world: the
            // launcher is another MPI's than the one linked in, and each
            // rank would run the whole sweep.
            return Err((
                exit::BAD_INPUT,
                format!(
                    "sabo sweep: started as one of {} ranks ({}={}), but the MPI library this sabo was                      built with sees one rank only: start it with the mpirun of the MPI it was built                      against (`MPICC` at build time picks it; README: Sweeps on a cluster)",
                    launch.ranks, launch.variable, launch.ranks
                ),
            ));
        }
        return sweep::sweep_local(args, registry);
    }
    if threading < Threading::Funneled {
        // Rank 0 runs a variant on a thread of its own while its main
        // thread talks MPI; an MPI without thread support gets only the
        // main thread's calls all the same.
        tracing::warn!("this MPI offers no thread support ({threading:?}); rank 0 runs variants on a thread anyway");
    }
    if world.rank() == 0 {
        root(args, registry, &world)
    } else {
        worker(registry, &world)
    }
}

/// Rank 0: plans and prepares the sweep, runs variants on one thread and
/// hands the others out, then writes the aggregate. A sweep that cannot
/// start still tells every rank to stop.
fn root(args: &SweepArgs, registry: &LoadRegistry, world: &SimpleCommunicator) -> Result<u8, (u8, String)> {
    let ranks = world.size() as usize;
    let planned = match args.jobs {
        Some(j) if j > 1 => Err((
            exit::BAD_INPUT,
            format!(
                "sabo sweep: --jobs {j} under MPI: each of the {ranks} ranks runs one variant at a time; \
                 start one rank per core (mpirun -np N) and leave --jobs out"
            ),
        )),
        _ => sweep::plan(args, registry),
    };
    let mut planned = match planned {
        Ok(p) => p,
        Err(e) => {
            serve(world, None);
            return Err(e);
        }
    };
    // The variants' folders as every rank finds them, whatever its
    // working directory (rank 0's own runs too: the same paths in every
    // summary).
    if let Ok(out) = std::path::absolute(&planned.out) {
        planned.out = out;
    }
    planned.log_start(&format!("{ranks} MPI ranks"));
    let board = Board::new(&planned, args.no_progress, true);
    sweep::run_pool(&board, 1, registry, Some(0), |b| serve(world, Some(b)));
    let ran = board.into_ran();
    sweep::finish(planned, ran, ranks, Some(ranks))
}

/// Rank 0's main thread: answers every other rank's requests from `board`
/// (none: stop at once) until each has been told to stop.
fn serve(world: &SimpleCommunicator, board: Option<&Board>) {
    let mut running = world.size() - 1;
    while running > 0 {
        let Some(message) = world.any_process().immediate_matched_probe_with_tag(REQUEST) else {
            std::thread::sleep(POLL);
            continue;
        };
        let (bytes, status) = message.matched_receive_vec::<u8>();
        let rank = status.source_rank();
        match serde_json::from_slice::<Request>(&bytes) {
            Ok(Request {
                done: Some((k, outcome)),
            }) => {
                if let Some(b) = board {
                    b.record(k, outcome, Some(rank));
                }
            }
            Ok(Request { done: None }) => {}
            Err(e) => tracing::error!("rank {rank} sent a request that does not parse ({e}): ignored"),
        }
        let next = board.and_then(|b| {
            let k = b.take()?;
            Some(Assignment::Run {
                variant: k,
                dir: b.planned().variant_dir(k),
            })
        });
        let answer = next.unwrap_or_else(|| {
            running -= 1;
            Assignment::Stop
        });
        world
            .process_at_rank(rank)
            .send_with_tag(&to_bytes(&answer)[..], ASSIGN);
    }
}

/// A worker rank: asks rank 0 for a variant, runs it, reports it with the
/// next request, until told to stop.
fn worker(registry: &LoadRegistry, world: &SimpleCommunicator) -> Result<u8, (u8, String)> {
    let root = world.process_at_rank(0);
    let mut done = None;
    loop {
        root.send_with_tag(&to_bytes(&Request { done: done.take() })[..], REQUEST);
        let (bytes, _) = root.receive_vec_with_tag::<u8>(ASSIGN);
        match serde_json::from_slice::<Assignment>(&bytes) {
            Ok(Assignment::Run { variant, dir }) => done = Some((variant, sweep::run_variant(&dir, registry))),
            Ok(Assignment::Stop) => return Ok(exit::OK),
            Err(e) => {
                return Err((
                    exit::RUNTIME,
                    format!("rank {}: rank 0 sent an answer that does not parse: {e}", world.rank()),
                ));
            }
        }
    }
}

/// A message's bytes (JSON).
fn to_bytes(message: &impl Serialize) -> Vec<u8> {
    serde_json::to_vec(message).unwrap_or_default()
}
