//! `dh-verify`: the dhrobot command line.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use dh_model::RobotSpec;

/// Expand robot descriptions into straight-line Rust, count its operations, check it.
#[derive(Parser)]
#[command(name = "dh-verify", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the formatted Rust that `#[derive(DhRobot)]` emits for a spec file.
    Expand {
        /// The robot description (TOML).
        spec: PathBuf,
        /// The type the impl is for.
        #[arg(long, default_value = "Robot")]
        type_name: String,
        /// Print how long the derivation and formatting took to stderr.
        #[arg(long)]
        timing: bool,
    },
    /// Operation counts (add, mul, div, sqrt, sin/cos) of every emitted function.
    Ops {
        /// The robot description (TOML).
        spec: PathBuf,
        /// Print JSON: {"<function>": {"add": n, "mul": n, "div": n, "sqrt": n, "trig": n}, ...}.
        #[arg(long)]
        json: bool,
    },
}

fn load(path: &PathBuf) -> Result<RobotSpec, ExitCode> {
    RobotSpec::from_toml_file(path).map_err(|e| {
        eprintln!("{e}");
        ExitCode::from(2)
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Expand {
            spec,
            type_name,
            timing,
        } => {
            let spec = match load(&spec) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let start = Instant::now();
            let code = dh_codegen::expand_pretty(&spec, &type_name);
            if timing {
                eprintln!(
                    "expanded {} in {:.3} s",
                    spec.name,
                    start.elapsed().as_secs_f64()
                );
            }
            print!("{code}");
        }
        Command::Ops { spec, json } => {
            let spec = match load(&spec) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let counts = dh_codegen::Generated::new(&spec).op_counts();
            if json {
                let map: serde_json::Map<String, serde_json::Value> = counts
                    .iter()
                    .map(|(name, o)| {
                        (
                            name.to_string(),
                            serde_json::json!({"add": o.add, "mul": o.mul, "div": o.div, "sqrt": o.sqrt, "trig": o.trig}),
                        )
                    })
                    .collect();
                println!(
                    "{}",
                    serde_json::to_string_pretty(&map).expect("plain JSON")
                );
            } else {
                println!(
                    "{:<20} {:>6} {:>6} {:>5} {:>5} {:>5}",
                    "function", "add", "mul", "div", "sqrt", "trig"
                );
                for (name, o) in counts {
                    println!(
                        "{name:<20} {:>6} {:>6} {:>5} {:>5} {:>5}",
                        o.add, o.mul, o.div, o.sqrt, o.trig
                    );
                }
            }
        }
    }
    ExitCode::SUCCESS
}
