//! Execution: one packing's run loop ([`run`]), the bounded worker pool that runs jobs
//! ([`pool`]), what jobs will cost before they run ([`forecast`]), the check that a job
//! fits this machine's memory ([`memory`]), Slurm's command line ([`slurm`]) and the
//! planning of a cluster submission ([`submit`]).

pub mod forecast;
pub mod memory;
pub mod pool;
pub mod run;
pub mod slurm;
pub mod submit;
