//! Plots one log: `cargo run --release -p quatcopter-plot --example plot_log -- runs/paper-loop/log.csv [out_dir] [max_rotor_speed]`.
//! `out_dir` defaults to `plots/` beside the log.

use std::path::PathBuf;
use std::time::Instant;

use quatcopter_plot::{Annotations, plot_all, read_log};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let log_path = PathBuf::from(
        args.next()
            .ok_or("usage: plot_log LOG.csv [OUT_DIR] [MAX_ROTOR_SPEED]")?,
    );
    let out = match args.next() {
        Some(o) => PathBuf::from(o),
        None => log_path.with_file_name("plots"),
    };
    let max_rotor_speed = args.next().map(|s| s.parse::<f64>()).transpose()?;
    let start = Instant::now();
    let log = read_log(&log_path)?;
    let read = start.elapsed();
    let figures = plot_all(
        &log,
        &out,
        &Annotations {
            max_rotor_speed,
            snapshot_times: None,
            ..Annotations::default()
        },
    )?;
    let total = start.elapsed();
    for f in &figures {
        println!("{:15} {}  {}", f.name, f.png.display(), f.svg.display());
    }
    println!(
        "{} rows; read {:.3} s, total {:.3} s",
        log.len(),
        read.as_secs_f64(),
        total.as_secs_f64()
    );
    Ok(())
}
