//! The aggregate table of a sweep, `sweep.csv` ([`crate::names::SWEEP_CSV`]):
//! its type, and every column it can have for a sweep file (with which
//! [`crate::plan::check_figures`] checks the figures before any variant
//! runs). Its rows are made by [`crate::aggregate`].

use sabo_report::csv;

use crate::schema::SweepFile;

/// The aggregate: column names and rows of cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The column names.
    pub columns: Vec<String>,
    /// The rows, one per variant, a cell per column.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The column's index.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let header: Vec<&str> = self.columns.iter().map(String::as_str).collect();
        let mut w = csv::Writer::new(&header);
        for r in &self.rows {
            w.row(r);
        }
        w.finish()
    }
}

/// Every column `sweep.csv` can have for the sweep file `def` whose
/// variants have the walls `walls` (the columns the aggregate's rows make,
/// [`crate::aggregate::table`], per wall for each wall: which of them a run
/// fills depends on its results, e.g. K only for side walls, `front_` only
/// under a back pressure). Keep in step with the aggregate's rows.
pub fn possible_columns(def: &SweepFile, walls: &[String]) -> Vec<String> {
    let mut c: Vec<String> = ["variant", "folder"].map(String::from).to_vec();
    c.extend(def.axes.iter().map(|a| a.label().to_string()));
    if def.replicates.is_some() {
        c.push("seed".into());
    }
    for k in [
        "status",
        "end_reason",
        "wall_time_s",
        "simulated_time_s",
        "steps",
        "particles",
        "k_height_mean_side",
        "k_height_median_side",
        "k_depth_mean_side",
        "k_depth_median_side",
        "k_aggregate_side",
        "ref_k0_jaky",
        "ref_ka_rankine",
        "ref_ka_coulomb",
        "solid_fraction",
        "balance_x",
        "balance_y",
    ] {
        c.push(k.into());
    }
    for w in walls {
        for k in [
            "k_height_mean",
            "k_height_median",
            "k_depth_mean",
            "k_depth_median",
            "k_depth_sd",
            "k_aggregate",
            "k_count",
            "thrust_n_per_m",
            "height_of_application_m",
            "moment_n_m_per_m",
            "shear_n_per_m",
        ] {
            c.push(format!("{k}_{w}"));
        }
        for k in [
            "back_pressure_pa",
            "mean_over_p",
            "lower_over_p",
            "middle_over_p",
            "upper_over_p",
            "thrust_over_p_m",
            "height_of_application_m",
            "moment_over_p_m2",
            "thrust_over_applied",
        ] {
            c.push(format!("front_{w}_{k}"));
        }
    }
    c
}
