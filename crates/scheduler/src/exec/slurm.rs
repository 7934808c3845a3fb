//! Slurm: the sbatch scripts of a submission, `sbatch` and `squeue`.
//!
//! A submission is one job array (task `I` runs `fbpack worker --shard I/M` on its own
//! shard, see [`crate::storage::shard`]) and one merge job that depends on it
//! (`--dependency=afterany`: it also runs after a task died or hit its time limit, so the
//! checkpoints of every task reach the main database; merging is idempotent, so running
//! it after a failed task does no harm). Tasks get `--signal=B:USR1@SECS`: Slurm sends
//! SIGUSR1 to the batch step that many seconds before the time limit; the script `exec`s
//! the worker, so the worker itself gets it, checkpoints and exits cleanly.

use std::path::{Path, PathBuf};
use std::process::Command;

use thiserror::Error;

/// Seconds before the time limit at which a task is asked to checkpoint (SIGUSR1).
pub const SIGNAL_SECONDS: u32 = 120;

/// What a submission asks of Slurm.
#[derive(Clone, Debug, PartialEq)]
pub struct SbatchOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` of each task (Slurm's formats: `MM`, `HH:MM:SS`, `D-HH`, …).
    pub time: Option<String>,
    /// At most this many tasks at once (`--array=0-N%K`).
    pub array_limit: Option<usize>,
    /// `--cpus-per-task`; the worker runs this many threads.
    pub cpus_per_task: usize,
    /// Seconds between checkpoints of a running job in a task.
    pub checkpoint_every: f64,
    /// Seconds before the time limit at which a task checkpoints ([`SIGNAL_SECONDS`]).
    pub signal_seconds: u32,
}

/// Why a Slurm command failed.
#[derive(Debug, Error)]
pub enum SlurmError {
    /// The command could not be started (not installed, not on `PATH`).
    #[error("cannot run `{command}`: {source} (is Slurm installed and on PATH?)")]
    Spawn {
        /// The command line.
        command: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The command ran and failed.
    #[error("`{command}` failed ({status}): {stderr}")]
    Failed {
        /// The command line.
        command: String,
        /// Its exit status.
        status: String,
        /// Its standard error, trimmed.
        stderr: String,
    },
    /// The command's output was not understood.
    #[error("`{command}`: unexpected output `{output}`")]
    Output {
        /// The command line.
        command: String,
        /// What it printed.
        output: String,
    },
}

/// Quotes a string for a POSIX shell (single quotes).
pub fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_./=:,+%@".contains(&b))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn q(p: &Path) -> String {
    shell_quote(&p.display().to_string())
}

/// The array's batch script: task `$SLURM_ARRAY_TASK_ID` of `tasks` runs the worker on
/// its shard in `dir`. `fbpack` is the binary the tasks run (on a shared filesystem).
pub fn array_script(
    study: &str,
    fbpack: &Path,
    dir: &Path,
    tasks: usize,
    o: &SbatchOptions,
) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!(
        "#SBATCH --job-name={}\n",
        shell_quote(&format!("fbpack-{study}"))
    ));
    let limit = o.array_limit.map_or(String::new(), |k| format!("%{k}"));
    s.push_str(&format!(
        "#SBATCH --array=0-{}{limit}\n",
        tasks.saturating_sub(1)
    ));
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", o.cpus_per_task));
    s.push_str("#SBATCH --ntasks=1\n");
    if let Some(p) = &o.partition {
        s.push_str(&format!("#SBATCH --partition={}\n", shell_quote(p)));
    }
    if let Some(t) = &o.time {
        s.push_str(&format!("#SBATCH --time={}\n", shell_quote(t)));
    }
    s.push_str(&format!("#SBATCH --signal=B:USR1@{}\n", o.signal_seconds));
    s.push_str(&format!(
        "#SBATCH --output={}\n",
        q(&dir.join("logs/task-%a.out"))
    ));
    s.push_str("#SBATCH --open-mode=append\n");
    s.push_str(&format!(
        "# fbpack study `{study}`: {tasks} tasks, each on its own SQLite shard in this directory.\n\
         # The worker is exec'd so that it receives SIGUSR1 {} s before the time limit itself:\n\
         # it checkpoints every running job into its shard and exits 0; `fbpack submit` again\n\
         # resumes from those checkpoints once they are merged.\n",
        o.signal_seconds
    ));
    s.push_str(&format!(
        "exec {} worker --shard-dir {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{tasks}\" --jobs {} --checkpoint-every {}\n",
        q(fbpack),
        q(dir),
        o.cpus_per_task,
        o.checkpoint_every
    ));
    s
}

/// The merge job's batch script: folds every shard of `dir` into `db`.
pub fn merge_script(
    study: &str,
    fbpack: &Path,
    db: &Path,
    dir: &Path,
    o: &SbatchOptions,
) -> String {
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!(
        "#SBATCH --job-name={}\n",
        shell_quote(&format!("fbpack-merge-{study}"))
    ));
    s.push_str("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
    if let Some(p) = &o.partition {
        s.push_str(&format!("#SBATCH --partition={}\n", shell_quote(p)));
    }
    s.push_str(&format!(
        "#SBATCH --output={}\n",
        q(&dir.join("logs/merge.out"))
    ));
    s.push_str("#SBATCH --open-mode=append\n");
    s.push_str(
        "# Runs after every task of the array has ended (afterany: also after a task failed,\n\
         # so that its checkpoints are kept). Merging is idempotent.\n",
    );
    s.push_str(&format!(
        "exec {} merge --db {} --submission {}\n",
        q(fbpack),
        q(db),
        q(dir)
    ));
    s
}

fn command_line(program: &str, args: &[String]) -> String {
    std::iter::once(program.to_string())
        .chain(args.iter().map(|a| shell_quote(a)))
        .collect::<Vec<_>>()
        .join(" ")
}

fn run(program: &str, args: &[String]) -> Result<String, SlurmError> {
    let command = command_line(program, args);
    let out = Command::new(program)
        .args(args)
        .output()
        .map_err(|source| SlurmError::Spawn {
            command: command.clone(),
            source,
        })?;
    if !out.status.success() {
        return Err(SlurmError::Failed {
            command,
            status: out.status.to_string(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// `sbatch --parsable [extra…] SCRIPT`: the new job's id.
pub fn sbatch(script: &Path, extra: &[String]) -> Result<String, SlurmError> {
    let mut args = vec!["--parsable".to_string()];
    args.extend(extra.iter().cloned());
    args.push(script.display().to_string());
    let out = run("sbatch", &args)?;
    // --parsable prints "jobid" or "jobid;cluster"
    let id = out.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(SlurmError::Output {
            command: command_line("sbatch", &args),
            output: out.trim().to_string(),
        });
    }
    Ok(id)
}

/// One queued or running job (or array task) as `squeue` reports it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QueuedTask {
    /// The job id (of the array, for an array task).
    pub job: String,
    /// The array task id, for an array task.
    pub task: Option<String>,
    /// Slurm's state (`PENDING`, `RUNNING`, `COMPLETING`, …).
    pub state: String,
    /// Time used.
    pub time: String,
    /// Time limit.
    pub limit: String,
    /// Node list, or the reason it waits.
    pub reason: String,
}

/// The queued and running tasks of these jobs (`squeue -r`, one line per array task).
/// Jobs that have left the queue are simply absent.
pub fn squeue(jobs: &[String]) -> Result<Vec<QueuedTask>, SlurmError> {
    if jobs.is_empty() {
        return Ok(Vec::new());
    }
    let args = vec![
        "--noheader".to_string(),
        "--array".to_string(),
        format!("--jobs={}", jobs.join(",")),
        "--format=%A|%F|%K|%T|%M|%l|%R".to_string(),
    ];
    let out = match run("squeue", &args) {
        Ok(o) => o,
        // squeue refuses a list whose every job has left the queue
        Err(SlurmError::Failed { stderr, .. }) if stderr.contains("Invalid job id") => {
            return Ok(Vec::new())
        }
        Err(e) => return Err(e),
    };
    let tasks = parse_squeue(&out).ok_or_else(|| SlurmError::Output {
        command: command_line("squeue", &args),
        output: out.trim().to_string(),
    })?;
    // asked for by id, squeue also lists jobs that ended a moment ago
    Ok(tasks.into_iter().filter(|t| !is_final(&t.state)).collect())
}

/// Whether a Slurm job state is one a job never leaves.
pub fn is_final(state: &str) -> bool {
    matches!(
        state,
        "COMPLETED"
            | "CANCELLED"
            | "FAILED"
            | "TIMEOUT"
            | "NODE_FAIL"
            | "PREEMPTED"
            | "OUT_OF_MEMORY"
            | "BOOT_FAIL"
            | "DEADLINE"
    )
}

/// Parses `squeue --format=%A|%F|%K|%T|%M|%l|%R` lines.
fn parse_squeue(out: &str) -> Option<Vec<QueuedTask>> {
    let mut tasks = Vec::new();
    for line in out.lines().filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.trim().splitn(7, '|').collect();
        if f.len() != 7 {
            return None;
        }
        // %F is the array's job id (or "N/A" / the job id itself when not an array)
        let array = f[1].trim();
        let (job, task) = if array.is_empty() || array == "N/A" || f[2].trim() == "N/A" {
            (f[0].trim().to_string(), None)
        } else {
            (array.to_string(), Some(f[2].trim().to_string()))
        };
        tasks.push(QueuedTask {
            job,
            task,
            state: f[3].trim().to_string(),
            time: f[4].trim().to_string(),
            limit: f[5].trim().to_string(),
            reason: f[6].trim().to_string(),
        });
    }
    Some(tasks)
}

/// The default shard root of a database: `DB.shards` beside it.
pub fn default_shard_root(db: &Path) -> PathBuf {
    let mut s = db.as_os_str().to_owned();
    s.push(".shards");
    PathBuf::from(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> SbatchOptions {
        SbatchOptions {
            partition: Some("short".into()),
            time: Some("00:10:00".into()),
            array_limit: Some(4),
            cpus_per_task: 2,
            checkpoint_every: 30.0,
            signal_seconds: SIGNAL_SECONDS,
        }
    }

    #[test]
    fn the_array_script_asks_for_what_was_given() {
        let s = array_script(
            "tiny",
            Path::new("/opt/fb pack/fbpack"),
            Path::new("/scratch/db.shards/tiny-1"),
            7,
            &opts(),
        );
        for line in [
            "#SBATCH --array=0-6%4\n",
            "#SBATCH --cpus-per-task=2\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --time=00:10:00\n",
            "#SBATCH --signal=B:USR1@120\n",
            "#SBATCH --output=/scratch/db.shards/tiny-1/logs/task-%a.out\n",
            "exec '/opt/fb pack/fbpack' worker --shard-dir /scratch/db.shards/tiny-1 --shard \"${SLURM_ARRAY_TASK_ID}/7\" --jobs 2 --checkpoint-every 30\n",
        ] {
            assert!(s.contains(line), "missing {line:?} in\n{s}");
        }
        let mut o = opts();
        o.partition = None;
        o.time = None;
        o.array_limit = None;
        let s = array_script("tiny", Path::new("fbpack"), Path::new("d"), 1, &o);
        assert!(s.contains("#SBATCH --array=0-0\n"), "{s}");
        assert!(!s.contains("--partition") && !s.contains("--time"), "{s}");
    }

    #[test]
    fn the_merge_script_merges_the_submission() {
        let s = merge_script(
            "tiny",
            Path::new("/bin/fbpack"),
            Path::new("/d/main's.sqlite"),
            Path::new("/d/s"),
            &opts(),
        );
        assert!(
            s.contains("exec /bin/fbpack merge --db '/d/main'\\''s.sqlite' --submission /d/s\n"),
            "{s}"
        );
    }

    #[test]
    fn squeue_lines_parse() {
        let out = "101|100|1|RUNNING|0:05|10:00|localhost\n102|100|2|PENDING|0:00|10:00|(Resources)\n200|N/A|N/A|PENDING|0:00|5:00|(Dependency)\n";
        let t = parse_squeue(out).unwrap();
        assert_eq!(t.len(), 3);
        assert_eq!(
            (t[0].job.as_str(), t[0].task.as_deref()),
            ("100", Some("1"))
        );
        assert_eq!(t[1].reason, "(Resources)");
        assert_eq!((t[2].job.as_str(), t[2].task.as_deref()), ("200", None));
        assert!(parse_squeue("garbage\n").is_none());
    }

    #[test]
    fn a_missing_program_is_named() {
        let e = run("fbpack-no-such-program", &["x".into()]).unwrap_err();
        assert!(e.to_string().contains("fbpack-no-such-program x"), "{e}");
    }
}
