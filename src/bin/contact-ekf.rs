//! `contact-ekf`: the headless API on the command line, with Monte Carlo
//! batches spread over every core. Its results are the bits
//! `runScenario` and `runMonteCarlo` give in WebAssembly for the same
//! config, whatever the thread count (each run's seeds come from its index,
//! and the runs are tallied in index order).
//!
//!     cargo run --release --features cli --bin contact-ekf -- --help

use clap::{Parser, Subcommand};
use contact_ekf::error::Error;
use contact_ekf::run::config::{RecordedContact, ScenarioConfig, WrenchRow};
use contact_ekf::run::csv::{import_wrench_csv, ImportOptions, MAX_BYTES};
use contact_ekf::run::montecarlo::{system_clock, MonteCarlo, MonteCarloConfig};
use contact_ekf::run::plain::Plain;
use contact_ekf::run::scenario::run_scenario;
use rayon::prelude::*;
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// The work one batch may take here: 100 times the page's budget, since
/// this has every core and a progress line, and Ctrl-C stops it.
const CLI_BUDGET: usize = 100 * contact_ekf::run::montecarlo::MAX_BATCH_SAMPLES;

#[derive(Parser)]
#[command(
    name = "contact-ekf",
    version,
    about = "Identify how a grasped peg sits and touches, from wrist force readings (Chua et al., Robotica 2001)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scenario and print its result as runScenario gives it (JSON).
    Scenario {
        /// The config, as runScenario takes it (JSON); `-` reads standard input.
        config: PathBuf,
        /// Recorded wrench CSV files, one contact each or with a `contact`
        /// column, as parseWrenchCsv reads them; they replace the config's
        /// simulated data.
        #[arg(long, num_args = 1..)]
        csv: Vec<PathBuf>,
        /// How to read the CSV files where their headers do not say, as
        /// importWrenchCsv's options (JSON): `{"torque_unit": "N·mm"}`,
        /// `{"columns": {"Fx": "force_1"}}`, counts per unit.
        #[arg(long)]
        import: Option<String>,
        /// Write the result here instead of to standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run a Monte Carlo batch and print its result as runMonteCarlo gives
    /// it (JSON), with progress on standard error.
    Montecarlo {
        /// The batch's config, as runMonteCarlo takes it (JSON); `-` reads standard input.
        config: PathBuf,
        /// Threads to run on (default: every core).
        #[arg(long)]
        threads: Option<usize>,
        /// Write the result here instead of to standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// What went wrong, said as the page and the API say it.
struct Failure(String);

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure(e.to_string())
    }
}

/// The text of `path` (`-`: standard input), reading no more than
/// [`MAX_BYTES`] of it: a larger input (`/dev/zero`, say) is refused
/// without reading the rest.
fn read(path: &PathBuf) -> Result<String, Failure> {
    let fail = |e: std::io::Error| Failure(format!("{}: {e}", path.display()));
    let source: Box<dyn std::io::Read> = if path.as_os_str() == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(std::fs::File::open(path).map_err(fail)?)
    };
    let mut bytes = Vec::new();
    source.take(MAX_BYTES as u64 + 1).read_to_end(&mut bytes).map_err(fail)?;
    if bytes.len() > MAX_BYTES {
        let mb = MAX_BYTES / 1_048_576;
        return Err(Failure(format!("{}: more than {mb} MB, the most this tool reads", path.display())));
    }
    String::from_utf8(bytes).map_err(|_| Failure(format!("{}: not UTF-8 text", path.display())))
}

fn plain(path: &PathBuf) -> Result<Plain, Failure> {
    serde_json::from_str(&read(path)?).map_err(|e| Failure(format!("{}: not JSON: {e}", path.display())))
}

fn write(out: Option<&PathBuf>, value: &impl serde::Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Failure(format!("could not write the result: {e}")))?;
    match out {
        Some(path) => std::fs::write(path, text + "\n").map_err(|e| Failure(format!("{}: {e}", path.display()))),
        None => writeln!(std::io::stdout(), "{text}").map_err(|e| Failure(format!("standard output: {e}"))),
    }
}

fn scenario(config: &PathBuf, csv: &[PathBuf], import: Option<&str>, out: Option<&PathBuf>) -> Result<(), Failure> {
    let mut config = ScenarioConfig::from_plain(plain(config)?)?;
    let options: ImportOptions = match import {
        None => ImportOptions::default(),
        Some(json) => {
            let value: Plain = serde_json::from_str(json).map_err(|e| Failure(format!("--import: not JSON: {e}")))?;
            value.read().map_err(|e| Failure(format!("--import: {e}")))?
        }
    };
    if !csv.is_empty() {
        let mut contacts = Vec::new();
        for file in csv {
            let read =
                import_wrench_csv(&read(file)?, &options).map_err(|e| Failure(format!("{}: {e}", file.display())))?;
            // The time column gives the sample period, unless the config does.
            if config.sample_period_s.is_none() {
                config.sample_period_s = read.sample_period_s;
            }
            contacts
                .extend(read.measurements.into_iter().map(|c| RecordedContact(c.into_iter().map(WrenchRow).collect())));
        }
        config.measurements = Some(contacts);
    }
    write(out, &run_scenario(&config)?)
}

fn montecarlo(config: &PathBuf, threads: Option<usize>, out: Option<&PathBuf>) -> Result<(), Failure> {
    let config = MonteCarloConfig::from_plain(plain(config)?)?;
    let mut batch = MonteCarlo::with_budget(&config, CLI_BUDGET, system_clock)?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        // More threads than cores only add switching: four per core at most.
        let most = 4 * std::thread::available_parallelism().map_or(1, |n| n.get());
        if !(1..=most).contains(&n) {
            return Err(Failure(format!(
                "--threads must be from 1 to {most} (4 × this machine's {} cores), got {n}",
                most / 4
            )));
        }
        pool = pool.num_threads(n);
    }
    let pool = pool.build().map_err(|e| Failure(format!("could not start the threads: {e}")))?;
    let total = batch.total();
    // Runs in chunks made at once, tallied in index order.
    const CHUNK: usize = 2048;
    let mut err = std::io::stderr();
    while batch.done() < total {
        let start = batch.done();
        let end = total.min(start + CHUNK);
        let outcomes: Vec<_> = pool.install(|| (start..end).into_par_iter().map(|i| batch.outcome(i)).collect());
        for (outcome, seconds) in outcomes {
            batch.record(outcome, seconds);
        }
        let _ = write!(err, "\rcontact-ekf montecarlo: {end} of {total} runs ({}%)", end * 100 / total);
    }
    let _ = writeln!(err);
    write(out, &batch.result()?)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let done = match &cli.command {
        Command::Scenario { config, csv, import, out } => scenario(config, csv, import.as_deref(), out.as_ref()),
        Command::Montecarlo { config, threads, out } => montecarlo(config, *threads, out.as_ref()),
    };
    match done {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message)) => {
            eprintln!("contact-ekf: {message}");
            ExitCode::FAILURE
        }
    }
}
