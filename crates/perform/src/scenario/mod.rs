//! Scenario files: the TOML a test engineer writes to describe a test.
//!
//! A scenario is an instance of a mission (section 4.5.1): the world (a `grid` map plus
//! obstacles, some unknown to the vehicle), the vehicle and its starting state, the
//! autonomies under test (planners and their parameters), the tasks with their geometry, the
//! order of the tasks as event-labelled transitions, and how each task is scored. Values that
//! are scenario parameters may be ranges ([`Param`]), sampled per instance from the seed.
//!
//! # Schema (version 1)
//!
//! ```toml
//! schema = 1                      # optional: the format version
//! name = "case-study-1"           # required
//! description = "..."             # optional
//! mission = "waypoint navigation" # optional mission name (default: the scenario name)
//! seed = 1                        # default 0; `perform-cli run --seed N` overrides it
//! instances = 1                   # scenario instances drawn from the parameter ranges (default 1)
//! weight_policy = "normalise"     # normalise (default) | as-given: weights not summing to 1
//!
//! map = "maps/tank.toml"          # a grid map file (TOML, Moving AI .map, ROS map.yaml),
//!                                 # relative to this file; or an inline [map] table in the
//!                                 # grid crate's map TOML schema. Omit it for a scenario
//!                                 # that is scored from given values only.
//!
//! [origin]                        # optional: the world frame's place on the Earth, for
//! lat = 43.8253                   # logs in latitude and longitude (NMEA, an alog's
//! lon = -70.3304                  # NAV_LAT/NAV_LONG): degrees north and east, WGS 84
//! projection = "tangent"          # tangent (default: the local tangent plane, true north)
//!                                 # | utm (MOOS-IvP's local grid); see grid::geo
//!
//! [[obstacles]]                   # obstacles added to the map's true obstacles
//! shape = { kind = "rectangle", min = [8.0, 5.0], max = [10.0, 7.0] }   # a grid Obstacle
//! known = false                   # default true; false: not in the a-priori map, the
//!                                 # vehicle must detect it and replan
//! offset = [0.0, { range = [-1.0, 1.0] }]  # scenario parameter: shift in metres (default 0)
//!
//! [vehicle]
//! model = "tupps"                 # vehicle-sim preset (see vehicle-sim); default "tupps"
//! start = [1.0, 6.0]              # m, parameters
//! heading = 0.0                   # rad, counter-clockwise from east, parameter (default 0)
//! battery = 1.0                   # starting state of charge in [0, 1], parameter (default 1)
//! speed = 0.5                     # cruise speed commanded by guidance, m/s (default 0.5)
//! lookahead = 1.8                 # line-of-sight lookahead, m (default: twice the hull length)
//! config = { battery = { warning_fraction = 0.25 } }  # overrides of the vehicle-sim preset
//! position_uncertainty = 0.02     # m per position sample (eq 7.2; default 0)
//!
//! [current]                       # optional uniform current
//! velocity = [0.0, 0.05]          # m/s east, north; parameters
//!
//! [sim]
//! dt = 0.05                       # integration step, s (default 0.05)
//! log_interval = 0.1              # log period, s (default 0.1)
//! time_limit = 600.0              # s; the run stops and the current task fails (default 3600)
//!
//! [fast]                          # what `--fast` (CI) changes
//! dt = 0.1
//! log_interval = 0.5
//! params = { PRM = { nodes = 300 } }   # per-autonomy planner parameter overrides
//!
//! [[autonomy]]                    # each autonomy under test
//! name = "PFM/A*"                 # as shown in tables
//! planner = "hybrid"              # a planner registry name
//! params = { alpha = 100, beta = 10000, k_a = 300 }
//! speed = 0.5                     # cruise speed this autonomy commands (default: the vehicle's)
//! replan = true                   # replan around detected obstacles (default true)
//! given = { survey = { average_speed = 1.5 } }   # values given for this autonomy's runs,
//!                                 # by task or objective name (override measured ones)
//! # or, instead of planner/params, scripted paths per task (the "generic planner", figure
//! # 7.10): paths = { transit = [[x, y], ...] }; tasks without one fly straight.
//! # or kind = "external": a program run per instance and scored from its log, with
//! # command = ["./launch.sh", "{{ output_dir }}"], log = "log.csv", templates, timeout,
//! # env, workdir, alog (see crate::external for the keys, placeholders and world file).
//!
//! [[groups]]                      # optional scoring groups (platforms, task groups)
//! name = "asv"
//! weight = 0.5
//! parent = "..."                  # optional enclosing group
//!
//! [[tasks]]                       # the mission's tasks, in nominal order
//! name = "transit"
//! kind = "transit"                # transit | survey | search | deploy | station-keep | image
//!                                 # | dock | recover | endurance | any other name
//! platform = "asv"                # optional
//! group = "asv"                   # optional scoring group (default: the platform's group)
//! weight = 1.0                    # among its siblings; all or none of the siblings weighted
//! behaviours = ["avoid-new-obstacle"]
//! goal = [17.0, 6.0]              # transit: goal (parameters) ...
//! waypoints = [[x, y], ...]       # ... or a waypoint list (parameters)
//! goal_tolerance = 0.3            # m (default 0.5)
//! survey = { center = [8.0, 6.0], length = 10.0, width = 8.0, heading = 0.0, spacing = 1.0,
//!            turn = { kind = "direct" }, start_left = false, tolerance = 0.25,
//!            min_coverage = 0.9, planned = true }    # survey: a vehicle-sim lawnmower box;
//!                                 # legs planned by the autonomy unless planned = false
//! station = [x, y]                # station-keep: station, and
//! zone_radius = 5.0               #   zone that starts the measurement (m)
//! hold = 60.0                     #   seconds to hold after entering
//! dock = [x, y]                   # dock: dock position, approach_radius, capture_radius
//! object = [x, y]                 # search: the true object, and match_radius
//! detections = [{ t = 10.0, position = [x, y], probability = 0.8 }]  # search: the list
//! time_limit = 300.0              # s for this task
//! given = { image_clarity = "clear", deployed = true }   # values from the test engineer
//! score = { fis = "fis/case-study-1-5set.toml", inputs = { distance = "total_distance", cpa = "cpa" } }
//! #   fis: a FIS file (it2fuzzy schema) relative to this file, or an inline table
//! #   ([tasks.score.fis]); inputs: every fuzzy input bound to a metric (a
//! #   crate::metrics::Metric name, or a given value's name); output = "score" picks an output (default: the first);
//! #   rescale = { distance = [98.0, 196.0] } maps that metric range onto the input's domain
//! #   (the re-scaled sets of Case Study IV). A linguistic term enters as the centre of its
//! #   set's core.
//! # score = { binary = "deployed" }          0 or 10 from a boolean metric
//! # score = { prior = 8.5 }                  a score from earlier tests (lower/upper optional)
//! [[tasks.subtasks]]              # or: score subtasks, rolled up into this task (eq 8.9)
//! name = "detection-accuracy"
//! weight = 0.5
//! score = { ... }                 # subtasks nest the same way
//!
//! [[objectives]]                  # scored items spanning the whole run (Case Study V)
//! name = "endurance"
//! score = { fis = "...", inputs = { battery = "battery_remaining", completion = "survey_completion" } }
//!
//! [[transitions]]                 # task order as a graph; default: the tasks in order
//! from = "survey-1"               # a task or "start"
//! event = "detect-battery-charge-warning"
//! to = "transit-home"             # a task or "end"
//! on = "battery-warning"          # the run event that fires it: task-complete (default),
//!                                 # battery-warning, obstacle-detected, fault, timeout
//!
//! [[requirements]]                # optional: pass or fail (`run` exits 1 when one is
//! item = "transit"                #   not met); "mission" or a task or objective name
//! min = 7.0                       # the least score accepted, on [0, 10]
//! on = "crisp"                    # crisp (default) | lower: the interval's lower bound
//! autonomy = ["PFM/A*"]           # optional: the autonomies it applies to (default: all)
//! name = "safe transit"           # optional; default "ITEM ON >= MIN"
//!
//! [sweep]                         # optional: a sweep over these parameters, for
//!                                 # `perform-cli sweep` (the sweep crate reads and checks it;
//!                                 # `run` ignores it)
//! ```
//!
//! Every key is checked: an unknown key, a wrong type, a metric bound to no fuzzy input, a
//! negative weight, an unknown task in a transition - each is a [`ScenarioProblem`] naming
//! its line and column, and [`PerformError::Scenario`] carries every problem of the file
//! (a syntax error, an unknown key or a wrong type stops the parse and is reported alone).
//! Every default is resolved here, once: the built types' fields document theirs.
//!
//! # Layout
//!
//! `raw` is the serde schema; `build` turns it into the types of `types` and `scoring`,
//! one topic per file (`world`, `vehicle`, `autonomy`, `groups`, `tasks`, `transitions`,
//! `scoring`), recording problems in a shared `context`; `load` reads the files and hashes
//! what it read.
//!
//! [`Param`]: crate::Param
//! [`PerformError::Scenario`]: crate::PerformError::Scenario
//! [`ScenarioProblem`]: crate::ScenarioProblem

mod autonomy;
mod build;
mod context;
mod external;
mod groups;
mod load;
mod origin;
mod raw;
mod requirements;
mod scoring;
mod tasks;
mod transitions;
mod types;
mod vehicle;
mod world;

pub use scoring::{FisSource, InputBinding, ScoreSpec, ScoredItem};
pub use types::{
    AutonomySpec, FastSpec, GroupSpec, Guidance, ObjectiveSpec, ObstacleSpec, SCHEMA_VERSION,
    Scenario, SimSpec, SurveySpec, TaskGeometry, TaskSpec, Trigger, VEHICLE_MODELS, VehicleSpec,
};

pub use crate::metrics::MetricValue;
