//! The command line: `marmot run`, `check`, `formula`, `translate`, `collective`, `agent`, `deploy`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use mitl::Semantics;

use crate::report::Format;

/// Marmot: robust, decentralized control and time-constrained planning of multi-robot teams.
#[derive(Parser, Debug)]
#[command(name = "marmot", version, propagate_version = true)]
#[command(after_help = "\
Exit codes: 0 success (check: satisfied), 1 a negative answer (violated, or a scenario's \
expected verdict not met), 2 bad input or usage, 3 inconclusive (a finite word too short to decide).

Examples:
  marmot run                                   # the embedded default scenario (thesis Section 7.4)
  marmot run scenarios/thesis/ex2.1-wts-runs.toml --out out/ex2.1
  marmot check --formula 'G (req -> F[0,5] grant)' --word examples/trace.json
  marmot formula 'p U[1,3/2) q' --nnf")]
pub struct Cli {
    /// No progress lines and no hints on standard error (errors still go there).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scenario file: read it, dispatch on its `kind`, write results (the main job).
    #[command(after_help = "\
A scenario is a TOML file with `kind = \"...\"` at the top. Unknown keys are errors; relative
paths inside it are resolved against the file's directory. Known kinds: monitor, formation,
timed-plan, tube-nmpc, coupled-abstraction, navigation (`marmot new KIND` writes a template).

Examples:
  marmot run                                       # embedded default: thesis Section 7.4 (Ch. 7)
  marmot run scenarios/thesis/ex2.1-wts-runs.toml
  marmot run scenarios/thesis/ch3-formation.toml --out out/ch3  # figures, CSV traces
  marmot run scenarios/thesis/ex5.1-collective-words.toml --semantics strict --format json
  marmot run scenarios/thesis/ex5.1-timed-plan.toml  # plan runs for individual and team tasks
  marmot run scenarios/thesis/ch4-tube-nmpc.toml --out out/ch4  # tube-based NMPC (Chapter 4)
  marmot run scenarios/thesis/ch6-five-agents.toml  # coupled abstraction and synthesis (Chapter 6)
  marmot run scenarios/thesis/ch7-nexus.toml --out out/ch7  # plan, execute and check (Chapter 7)
  marmot run examples/my.toml --out results/      # results/summary.json
  marmot run --list                                # the shipped scenarios")]
    Run(RunArgs),
    /// Check an MITL formula against a timed word or a run of a WTS.
    #[command(after_help = "\
A word file is JSON (or TOML): {\"prefix\": [{\"props\": [\"green\"], \"time\": 0}, ...],
\"cycle\": [...], \"period\": 3}; without `cycle` and `period` the word is finite and the
verdict may be `inconclusive`. Times are numbers or exact strings like \"5/2\".

A WTS file (Def. 2.3; TOML, or JSON with the same keys) gives the labelled states, the
initial states, the weighted transitions and, optionally, named runs:
  initial = [\"s0\"]
  states = { s0 = [\"green\"], s1 = [], s2 = [] }      # state = the propositions that hold
  transitions = [
      { from = \"s0\", to = \"s1\", weight = 1.0 },   # weights: numbers or exact \"3/2\"
      { from = \"s1\", to = \"s0\", weight = 2.0 },   # optional: action = \"...\"
  ]
  runs.r1 = { cycle = [\"s0\", \"s1\"] }              # optional prefix = [...], then the cycle
A run is the name of a run in the WTS file's [runs] table, or inline: 's0 s1 (s2 s1)', the
parenthesised tail repeating forever. examples/ex2.1.toml is the thesis's Example 2.1.

--batch reads JSON lines {\"id\": \"run-7\", \"formula\": \"...\", \"word\": {...}, \"semantics\": \"strict\"}
(id and semantics optional) and writes one line per input, JSON by default:
{\"id\": \"run-7\", \"verdict\": \"...\"} or {\"id\": ..., \"error\": \"line N: ...\"}; with --format text,
`run-7: satisfied` (the line number when there is no id). It exits with the worst answer of its
lines: 2 if a line is bad, else 1 if one is violated, else 3 if one is inconclusive, else 0.

--log reads a timed word from a log, one letter per sample: a CSV file (a header row, a time
column --time, default `t`, in seconds, read exactly and strictly increasing, numeric cells, NaN
allowed) or an MCAP file's --topic (JSON, protobuf or ROS 2 CDR messages, log time as the time,
numeric fields as the columns, nested ones joined by `_`: pose.position.x is pose_position_x,
array elements by index). Each --prop NAME=PREDICATE defines a proposition that holds at the samples where
the predicate does: comparisons (< <= > >= == !=) of arithmetic expressions over the columns (a
column whose name is no identifier by its name with `_` for each other character: robot1-robot2
is robot1_robot2)
(+ - * / ^, abs, sqrt, min, max, exp, sin, cos, atan2, ...), joined by && and ||. Marmot's own
traces (trajectories.csv, traces/*.csv, run.mcap) are such logs.

Examples (the files are in examples/):
  marmot check --formula 'F[2,5] green' --word examples/r1.json
  marmot check -f 'F[10,25] home' --log examples/log.csv --prop 'home=robot1_x1 < -1'
  marmot check --formula 'G[0,5] green' --wts examples/ex2.1.toml --run 's0 (s1 s2 s1 s0)'
  marmot check --formula 'G (red -> G[0,2] !red)' --word examples/w2.json --semantics strict --format json
  marmot check --batch examples/lines.jsonl > verdicts.jsonl")]
    Check(CheckArgs),
    /// Parse an MITL formula and print it canonically, in negation normal form, and its size.
    #[command(after_help = "\
Examples:
  marmot formula 'always (p -> eventually[0,5] q)'
  marmot formula '!(p U[1,2] q)' --nnf --format json")]
    Formula(FormulaArgs),
    /// Translate an MITL formula into a timed Büchi automaton (Def. 2.15), exactly.
    #[command(after_help = "\
The automaton accepts a timed word iff the word satisfies the formula (docs/translation.md).
--to json (default) | dot (Graphviz) | tck (TChecker: tck-liveness -a couvscc -l accepting,div).
With --format text the automaton goes to standard output and its size (locations, edges,
clocks, largest constant) to standard error; --format json wraps both in one object.

Examples:
  marmot translate --formula 'F[10,25] mission13'
  marmot translate --formula 'G (red -> G[0,2] !red)' --semantics strict --to dot > a.dot
  marmot translate --formula 'G F[0,10] green' --to tck > green.tck
  marmot translate --formula 'G[0,120] !obs' --out out/obs   # out/obs/summary.json, automaton.json")]
    Translate(TranslateArgs),
    /// Compose agents' individual timed words into the collective timed word (Defs. 5.2-5.3).
    #[command(after_help = "\
FILE is a JSON (or TOML) object mapping agent names to timed words in the word format of
`marmot check` (finite or lasso). The collective word has a position at every instant some
agent reaches a new state (agents arriving together move together), labelled with the union
of the agents' current letters. Lasso words compose into a lasso whose period is the least
common multiple of theirs; if any word is finite, the result is finite and ends at the
earliest last letter. With --format text the word is printed as JSON in the word format.

Examples:
  marmot collective --words examples/plan-words.json
  marmot collective --words examples/words.json --format json --out out/collective")]
    Collective(CollectiveArgs),
    /// Write a commented template of a scenario kind, which `marmot run` accepts as it is.
    #[command(after_help = "\
Examples:
  marmot new monitor > my.toml && marmot run my.toml
  marmot new navigation --output robots.toml")]
    New(NewArgs),
    /// Run one robot of a tube-nmpc team in this process, over Zenoh (docs/runtime.md).
    #[command(after_help = "\
The agent loads the whole scenario, simulates its own plant and solves its own DFHOCP; it
exchanges predictions with the robots it senses on marmot/<scenario>/<robot>/{prediction,state}
and announces itself with a liveliness token on .../status. Zenoh runs in peer mode with
multicast scouting off; give each agent a --listen endpoint and --connect to the others'.

Examples:
  marmot agent scenarios/thesis/ch4-tube-nmpc.toml --robot 1 --listen tcp/127.0.0.1:7447
  marmot agent scenarios/thesis/ch4-tube-nmpc.toml --robot 2 --listen tcp/127.0.0.1:7448 \\
      --connect tcp/127.0.0.1:7447 --trace robot-2.json")]
    Agent(AgentArgs),
    /// Run a tube-nmpc scenario as one `marmot agent` process per robot on this machine.
    #[command(after_help = "\
Each agent gets a free loopback port; the run is assembled from the agents' trace files and
reported as `marmot run` reports it (summary.json, traces, figures), with the faults and the
traffic of the deployment under `deployment`. Agent logs and traces go to DIR/agents.

Examples:
  marmot deploy scenarios/thesis/ch4-tube-nmpc.toml --out out/ch4-deployed")]
    Deploy(DeployArgs),
}

impl Command {
    /// The command's name, as typed.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Run(_) => "run",
            Command::Check(_) => "check",
            Command::Formula(_) => "formula",
            Command::Translate(_) => "translate",
            Command::Collective(_) => "collective",
            Command::Agent(_) => "agent",
            Command::New(_) => "new",
            Command::Deploy(_) => "deploy",
        }
    }
}

/// `marmot new`.
#[derive(Args, Debug)]
pub struct NewArgs {
    /// The scenario kind.
    #[arg(value_parser = clap::builder::PossibleValuesParser::new(crate::scenario::KINDS))]
    pub kind: String,
    /// Write the template to this file (never over an existing one) instead of standard output.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `marmot agent`.
#[derive(Args, Debug)]
pub struct AgentArgs {
    /// The scenario file (kind tube-nmpc).
    pub scenario: PathBuf,
    /// The label of the robot to run.
    #[arg(long, value_name = "LABEL")]
    pub robot: String,
    /// A Zenoh configuration file (JSON5) for real networks: routers, TLS, other endpoints.
    #[arg(long, value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// An endpoint to listen on, e.g. tcp/127.0.0.1:7447 (repeatable).
    #[arg(long, value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// An endpoint of another agent to connect to (repeatable).
    #[arg(long, value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// How long a period waits for the neighbours' predictions before falling back.
    #[arg(long, value_name = "MS", default_value_t = 2000)]
    pub deadline_ms: u64,
    /// How long the start waits for the neighbours to appear.
    #[arg(long, value_name = "S", default_value_t = 30.0)]
    pub start_timeout_s: f64,
    /// Start period k no earlier than k * MS after period 0 (real-time pacing).
    #[arg(long, value_name = "MS")]
    pub pace_ms: Option<u64>,
    /// Write this agent's part of the run here (JSON), for `marmot deploy`.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Journal every period here; started again with it, the agent resumes after its last period.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Write every payload published, raw CDR, to DIR/{prediction,state}/PERIOD.cdr.
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub faults: FaultArgs,
}

/// Faults injected into the predictions an agent receives (docs/runtime.md).
#[derive(Args, Debug, Clone)]
pub struct FaultArgs {
    /// Drop each prediction with this probability (seeded: the same in every agent).
    #[arg(long, value_name = "P", default_value_t = 0.0)]
    pub loss: f64,
    /// Hold each prediction back by a delay drawn uniformly in A..B milliseconds.
    #[arg(long, value_name = "A..B")]
    pub delay_ms: Option<String>,
    /// The seed of the injected faults.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub fault_seed: u64,
}

/// `marmot deploy`.
#[derive(Args, Debug)]
pub struct DeployArgs {
    /// The scenario file (kind tube-nmpc).
    pub scenario: PathBuf,
    /// A Zenoh configuration file passed to every agent.
    #[arg(long, value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// The agents' period deadline.
    #[arg(long, value_name = "MS", default_value_t = 2000)]
    pub deadline_ms: u64,
    /// Kill every agent if the run takes longer.
    #[arg(long, value_name = "S", default_value_t = 600.0)]
    pub timeout_s: f64,
    /// Record each agent's payloads (raw CDR) under DIR/robot-LABEL.
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub faults: FaultArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub junit: JunitArgs,
}

/// Output options shared by every command that produces results.
#[derive(Args, Debug)]
pub struct OutputArgs {
    /// How to print results on standard output [default: text; json for `check --batch`].
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write summary.json and the command's other files into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `--junit`, for the commands that check something (`run`, `check`,
/// `deploy`); the others have no test case to write and do not take it.
#[derive(Args, Debug)]
pub struct JunitArgs {
    /// Write the checked formulas, guarantees and constraint families as JUnit XML here.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
}

impl OutputArgs {
    /// `--format`, or text when absent.
    pub fn format(&self) -> Format {
        self.format.unwrap_or_default()
    }
}

/// `marmot run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scenario file; the embedded default scenario when absent.
    pub scenario: Option<PathBuf>,
    /// List the shipped scenarios (the embedded default and scenarios/ under the working
    /// directory) with their names, and exit.
    #[arg(long, conflicts_with = "scenario")]
    pub list: bool,
    /// Evaluate every formula under this semantics, whatever the file says.
    #[arg(long, value_parser = parse_semantics)]
    pub semantics: Option<Semantics>,
    /// Stop beyond this many states: of any product or the search (timed-plan), of the
    /// explored product or the synthesis search (coupled-abstraction), of the planning
    /// products and searches (navigation); overrides the file.
    #[arg(long, value_name = "N")]
    pub max_states: Option<usize>,
    /// Stop before this many MiB are stored: by any product or the search (timed-plan), by the
    /// products with automata and their searches (coupled-abstraction), by the planning
    /// products and searches (navigation); default 4096; overrides the file.
    #[arg(long, value_name = "MIB")]
    pub max_memory: Option<usize>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub junit: JunitArgs,
}

/// `marmot collective`.
#[derive(Args, Debug)]
pub struct CollectiveArgs {
    /// The words: a JSON or TOML object mapping agent names to words.
    #[arg(long, value_name = "FILE")]
    pub words: PathBuf,
    /// The most positions the collective word may have (prefix and one
    /// cycle, the periods' least common multiple).
    #[arg(long, value_name = "N", default_value_t = mitl::collective::MAX_POSITIONS)]
    pub max_positions: usize,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
}

/// `marmot check`.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("input").required(true).args(["word", "wts", "batch", "log"])))]
pub struct CheckArgs {
    /// The MITL formula.
    #[arg(
        long,
        short = 'f',
        required_unless_present = "batch",
        conflicts_with = "batch"
    )]
    pub formula: Option<String>,
    /// A timed-word file (JSON or TOML; `-` for standard input).
    #[arg(long, value_name = "FILE")]
    pub word: Option<PathBuf>,
    /// A WTS file (TOML or JSON); use with --run.
    #[arg(long, value_name = "FILE", requires = "run")]
    pub wts: Option<PathBuf>,
    /// A run of the WTS: a name from its `[runs]` table, or inline.
    #[arg(
        long,
        requires = "wts",
        help = "A run of the WTS: a name from its [runs] table, or inline like 's0 (s1 s2)'"
    )]
    pub run: Option<String>,
    /// A log: CSV (a time column, numeric columns) or MCAP (`.mcap`, with --topic); use with --prop.
    #[arg(long, value_name = "FILE", requires = "prop")]
    pub log: Option<PathBuf>,
    /// The log's time column (CSV), in seconds [default: t].
    #[arg(long, value_name = "COLUMN", requires = "log")]
    pub time: Option<String>,
    /// The MCAP topic whose messages (JSON, protobuf, or ROS 2 CDR) are the samples (log time = time).
    #[arg(long, value_name = "TOPIC", requires = "log")]
    pub topic: Option<String>,
    /// A proposition of the formula as a predicate on a sample's numbers:
    /// NAME=PREDICATE, e.g. 'near_goal=dist < 0.3' (repeat for each).
    #[arg(long, value_name = "NAME=PREDICATE", requires = "log")]
    pub prop: Vec<String>,
    /// Refuse logs of more samples than this [default: 1000000].
    #[arg(long, value_name = "N", requires = "log")]
    pub max_samples: Option<usize>,
    /// JSON lines of {formula, word, semantics?} (`-` for standard input); writes JSON lines.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["out", "junit"])]
    pub batch: Option<PathBuf>,
    /// Weak (Def. 2.14: witnesses at l' >= l) or strict (l' > l).
    #[arg(long, value_parser = parse_semantics, default_value = "weak")]
    pub semantics: Semantics,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub junit: JunitArgs,
}

/// `marmot formula`.
#[derive(Args, Debug)]
pub struct FormulaArgs {
    /// The MITL formula.
    pub formula: String,
    /// Also print the negation normal form.
    #[arg(long)]
    pub nnf: bool,
    /// The largest negation normal form `--nnf` builds, in nodes (nested
    /// `<->` double their operands).
    #[arg(long, value_name = "NODES", default_value_t = crate::commands::formula::MAX_NNF_NODES)]
    pub max_nnf_nodes: u64,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
}

/// The printers of `marmot translate`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum AutomatonFormat {
    /// JSON: locations, edges, clocks, acceptance sets.
    #[default]
    Json,
    /// Graphviz DOT.
    Dot,
    /// TChecker input, degeneralized, with a divergence process.
    Tck,
}

/// `marmot translate`.
#[derive(Args, Debug)]
pub struct TranslateArgs {
    /// The MITL formula.
    #[arg(long, short = 'f')]
    pub formula: String,
    /// Weak (Def. 2.14: witnesses at l' >= l) or strict (l' > l).
    #[arg(long, value_parser = parse_semantics, default_value = "weak")]
    pub semantics: Semantics,
    /// How to print the automaton.
    #[arg(long, value_enum, default_value_t = AutomatonFormat::Json)]
    pub to: AutomatonFormat,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
}

fn parse_semantics(s: &str) -> Result<Semantics, String> {
    s.parse()
        .map_err(|e: mitl::semantics::UnknownSemantics| e.to_string())
}
