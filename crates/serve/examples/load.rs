//! Load on a running `fbpack serve` (scripts/bench-serve): REQUESTS requests from CLIENTS
//! concurrent clients (each one keep-alive connection), spread round-robin over the
//! pages, API calls, figures and assets of one study and one of its finished jobs.
//! Prints the median and other percentiles of the response time, per kind of request
//! too; exits non-zero if any response was not 200 or any request failed.
//!
//!     cargo run --release -p fbpack-serve --example load -- http://127.0.0.1:8080 STUDY [REQUESTS] [CLIENTS]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(60)))
        .build()
        .into()
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: load BASE_URL STUDY [REQUESTS=1000] [CLIENTS=20]");
        std::process::exit(2);
    }
    let base = args[0].trim_end_matches('/').to_string();
    let study = args[1].clone();
    let requests: usize = args.get(2).map_or(1000, |s| s.parse().expect("REQUESTS"));
    let clients: usize = args.get(3).map_or(20, |s| s.parse().expect("CLIENTS"));

    // one finished job of the study for the job views
    let mut resp = agent()
        .get(&format!("{base}/api/study/{study}"))
        .call()
        .expect("GET the study");
    let text = resp.body_mut().read_to_string().expect("the study's JSON");
    let v: serde_json::Value = serde_json::from_str(&text).expect("the study's JSON");
    let job = v["jobs"]
        .as_array()
        .and_then(|jobs| jobs.iter().find(|j| j["status"] == "done"))
        .and_then(|j| j["id"].as_str())
        .unwrap_or_else(|| panic!("study {study} has no finished job yet: {text:.300}"))
        .to_string();
    let paths: Vec<(&str, String)> = vec![
        ("page /", "/".into()),
        ("api studies", "/api/studies".into()),
        ("page study", format!("/study/{study}")),
        ("api study", format!("/api/study/{study}")),
        ("figure svg", format!("/study/{study}/figure.svg")),
        ("page job", format!("/job/{job}")),
        ("api job", format!("/api/job/{job}")),
        ("api packing", format!("/api/job/{job}/packing")),
        ("history svg", format!("/job/{job}/history.svg")),
        ("asset app.js", "/assets/app.js".into()),
    ];
    let next = Arc::new(AtomicUsize::new(0));
    let times: Arc<Mutex<Vec<(usize, f64)>>> = Arc::new(Mutex::new(Vec::with_capacity(requests)));
    let errors: Arc<Mutex<Vec<String>>> = Arc::new(Mutex::new(Vec::new()));
    let paths = Arc::new(paths);
    let start = Instant::now();
    let threads: Vec<_> = (0..clients)
        .map(|_| {
            let (next, times, errors, paths, base) = (
                next.clone(),
                times.clone(),
                errors.clone(),
                paths.clone(),
                base.clone(),
            );
            std::thread::spawn(move || {
                let agent = agent();
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    if k >= requests {
                        break;
                    }
                    let which = k % paths.len();
                    let url = format!("{base}{}", paths[which].1);
                    let t = Instant::now();
                    let result = agent.get(&url).call().and_then(|mut r| {
                        let status = r.status().as_u16();
                        r.body_mut()
                            .with_config()
                            .limit(64 << 20)
                            .read_to_vec()
                            .map(|b| (status, b.len()))
                    });
                    let ms = t.elapsed().as_secs_f64() * 1000.0;
                    match result {
                        Ok((200, n)) if n > 0 => times.lock().unwrap().push((which, ms)),
                        Ok((status, n)) => errors
                            .lock()
                            .unwrap()
                            .push(format!("{url}: status {status}, {n} bytes")),
                        Err(e) => errors.lock().unwrap().push(format!("{url}: {e}")),
                    }
                }
            })
        })
        .collect();
    for t in threads {
        t.join().expect("a client thread");
    }
    let wall = start.elapsed().as_secs_f64();
    let times = times.lock().unwrap();
    let errors = errors.lock().unwrap();
    let mut all: Vec<f64> = times.iter().map(|t| t.1).collect();
    all.sort_by(f64::total_cmp);
    println!(
        "{} requests from {clients} clients in {wall:.2} s ({:.0} requests/s): {} ok, {} errors",
        requests,
        requests as f64 / wall,
        times.len(),
        errors.len()
    );
    println!(
        "response time: median {:.2} ms, p90 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        percentile(&all, 0.5),
        percentile(&all, 0.9),
        percentile(&all, 0.99),
        all.last().copied().unwrap_or(f64::NAN)
    );
    for (i, (name, path)) in paths.iter().enumerate() {
        let mut t: Vec<f64> = times.iter().filter(|t| t.0 == i).map(|t| t.1).collect();
        t.sort_by(f64::total_cmp);
        println!(
            "  {name:<13} median {:>7.2} ms  max {:>7.2} ms  ({} requests)  {path}",
            percentile(&t, 0.5),
            t.last().copied().unwrap_or(f64::NAN),
            t.len()
        );
    }
    for e in errors.iter().take(10) {
        eprintln!("error: {e}");
    }
    if !errors.is_empty() {
        std::process::exit(1);
    }
}
