//! `--set PATH=VALUE`: parameter settings, shared by every command that loads a vehicle
//! ([`railride::model::paths`]).

use railride::Result;
use railride::model::paths::Setting;

/// The `--set` flags.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SetArgs {
    /// Set a parameter of the vehicle, as editing the file would: PATH=VALUE, repeatable (e.g.
    /// --set carbody.mass_kg=36000 --set element.secondary-front.stiffness_n_m=1.1e6);
    /// `railride model VEHICLE --params` lists the paths with their values and units.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

impl SetArgs {
    /// The settings, parsed.
    pub fn settings(&self) -> Result<Vec<Setting>> {
        self.set.iter().map(|s| Setting::parse(s, "set")).collect()
    }
}
