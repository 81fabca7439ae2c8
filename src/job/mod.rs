//! The jobs the commands run, as library calls: a chart of the solver's rigs
//! ([`chart`]), the certified design and its suggestions ([`design`]), the chart a
//! rigger holds read back ([`held`]), a drop or a mission planned from it ([`plan`]),
//! and the case counts they share ([`cases`]). The command line turns its flags into
//! these calls and prints what they return; nothing here knows a flag.
//!
//! ```no_run
//! use retrorig::data::Dataset;
//! use retrorig::job::{cases::Cases, chart::templates, design::DesignJob, held, plan::Planner};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let data = Dataset::load_dir("data".as_ref())?;
//! let tables = retrorig::solver::solve(&data.catalogue, data.catalogue.system().min_mass_kg)?;
//! let layout = templates(None)?; // the embedded templates, checked
//! let job = DesignJob::new(&data, &tables, &Cases::default(), &layout.template_files);
//! let (chart, _record) = job.chart(job.design(None, &|| {}));
//! println!("{} rows", chart.rows.len());
//! // A written chart read back as a rigger holds it, and one load planned from it:
//! let held = held::read_held("out/validation.json".as_ref(), &data, Some("data".as_ref()))?;
//! let card = Planner::new(data, held, &Cases::default())?
//!     .plan_load("6300 lb", &Default::default())?;
//! print!("{}", card.text());
//! # Ok(())
//! # }
//! ```

pub mod cases;
pub mod chart;
pub mod design;
pub mod held;
pub mod plan;
