//! `twotail params`: a robot file to start from, and the shipped robots
//! ([`twotail::data::robots`]).

use crate::args::{RobotArgs, robot_source};
use clap::Args;
use std::path::PathBuf;
use twotail::data::robots::{self, Source};

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(
    "The robot to print, as the FILE|NAME argument: a robot file or a shipped robot's name",
)))]
pub struct ParamsArgs {
    /// The robot to print: a shipped robot's name (see --list) as shipped, or a robot file as
    /// read (validated, every field filled in); default: the paper's Figure 2a robot.
    #[arg(value_name = "FILE|NAME", conflicts_with = "config")]
    robot: Option<PathBuf>,
    #[command(flatten)]
    config: RobotArgs,
    /// List the shipped robots, which every command takes by name as --config NAME (an
    /// existing file of that name wins), with the first sentence of their provenance.
    #[arg(long, conflicts_with_all = ["robot", "config"])]
    list: bool,
}

/// Longest provenance summary `--list` prints, in characters.
const SUMMARY_CHARS: usize = 100;

/// The first sentence of `provenance`, cut at a word before
/// [`SUMMARY_CHARS`] characters.
fn summary(provenance: &str) -> String {
    let first = provenance
        .split_once(". ")
        .map_or(provenance, |(s, _)| s)
        .trim_end_matches('.');
    if first.chars().count() <= SUMMARY_CHARS {
        return format!("{first}.");
    }
    let cut: String = first.chars().take(SUMMARY_CHARS).collect();
    let word = cut.rsplit_once(' ').map_or(cut.as_str(), |(w, _)| w);
    format!("{}...", word.trim_end_matches([',', ':', ';']))
}

/// The shipped robots, one a line: name, whether it is the default, and
/// what it is.
fn list() -> String {
    let width = robots::names().iter().map(|n| n.len()).max().unwrap_or(0);
    let mut text = String::new();
    for name in robots::names() {
        let tag = if name == "figure2a" { "(default) " } else { "" };
        let about = robots::provenance(name).map_or(String::new(), |p| summary(&p));
        text.push_str(&format!("{name:width$}  {tag}{about}\n"));
    }
    text
}

pub fn params(args: ParamsArgs) -> anyhow::Result<()> {
    if args.list {
        print!("{}", list());
        return Ok(());
    }
    let given = match (&args.robot, &args.config.config) {
        (Some(p), _) => Some(("<FILE|NAME>", p)),
        (None, Some(p)) => Some(("--config", p)),
        (None, None) => None,
    };
    let text = match given {
        None => twotail::Robot::default().to_json(),
        Some((flag, p)) => match robot_source(flag, p)? {
            Source::Shipped(name) => robots::text(name)
                .expect("a shipped name")
                .trim_end()
                .to_string(),
            file => file.robot()?.to_json(),
        },
    };
    println!("{text}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_summary_is_the_first_sentence_cut_at_a_word() {
        assert_eq!(summary("Short one. Then more."), "Short one.");
        let long = "word ".repeat(40);
        let s = summary(&long);
        assert!(
            s.ends_with("word...") && s.chars().count() <= SUMMARY_CHARS + 3,
            "{s}"
        );
    }
}
