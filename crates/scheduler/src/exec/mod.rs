//! Execution: the bounded worker pool that runs jobs ([`pool`]), the check that a job
//! fits this machine's memory ([`memory`]), Slurm's command line ([`slurm`]) and the
//! planning of a cluster submission ([`submit`]).

pub mod memory;
pub mod pool;
pub mod run;
pub mod slurm;
pub mod submit;
