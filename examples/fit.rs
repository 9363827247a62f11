//! The fit of the parameters the paper does not print, to every printed
//! entry of its eqs. 15, 17, 18 and 19, under each Turn map: the tables the
//! README and the app's *vs paper* dialog show, then each best fit as a
//! config for `contact-ekf scenario`.
//!
//!     cargo run --release --example fit

use contact_ekf::report::fit::Fits;
use contact_ekf::report::reproduction::{fit_table, maps_table, residual_table, table_markdown};

fn main() {
    let started = std::time::Instant::now();
    let fits = match Fits::compute() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let elapsed = started.elapsed();
    let tables = fit_table(&fits).and_then(|fit| maps_table(&fits).map(|maps| (fit, maps)));
    let (fit, maps) = match tables {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    println!("## One fit of the unstated parameters\n\n{}", table_markdown(&fit));
    println!("## The Turn maps side by side\n\n{}", table_markdown(&maps));
    println!("## Residual of every printed entry\n\n{}", table_markdown(&residual_table(&fits)));
    println!("## The best fits as configs\n");
    for (what, list) in [("eqs. 15, 17, 18 and 19", &fits.joint), ("eqs. 15, 17 and 18", &fits.without_19)] {
        for f in list {
            let config = f.best.config(f.turn);
            let json = serde_json::to_string(&config).unwrap_or_else(|e| format!("(not serialisable: {e})"));
            println!(
                "{} fitted to {what} ({} of 144 printed as the paper's):\n\n    {json}\n",
                f.turn.name(),
                f.reached()
            );
        }
    }
    eprintln!("fitted in {:.2} s", elapsed.as_secs_f64());
}
