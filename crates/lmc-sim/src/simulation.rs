//! What a run is asked: [`Simulation`], the one configuration that the CLI's flags and Python's
//! `lmc.simulate` keywords both fill — scenario, strategy, motor, the scenario's options and
//! the log — and its [`Simulation::run`] (configure, open the log, run, finish the log),
//! written once for both front ends.
use std::path::PathBuf;

use lmc_io::AnyMotor;

use crate::Error;
use crate::control::StrategyKind;
use crate::log::McapLog;
use crate::scenario::{self, ScenarioKind, ScenarioOptions};
use crate::sim::{Config, Summary, run};

/// Everything one run is asked with.
#[derive(Clone, Debug)]
pub struct Simulation<'a> {
    /// The named scenario.
    pub scenario: ScenarioKind,
    /// The reference strategy.
    pub strategy: StrategyKind,
    /// The motor (plant and strategies), of either kind.
    pub motor: AnyMotor,
    /// The scenario's options: speed, cycle, data, DC link, vehicle, repeats, temperatures.
    pub options: ScenarioOptions<'a>,
    /// Log every n-th 125 µs control tick instead of the scenario's own choice (0: no log).
    pub log_every: Option<u64>,
    /// The MCAP log to write, if any (written whole or not at all).
    pub log: Option<PathBuf>,
}

impl Simulation<'_> {
    /// The simulator's set-up of this run ([`scenario::config`] with the log interval).
    pub fn config(&self) -> Result<Config, Error> {
        let mut cfg = scenario::config(self.scenario, &self.motor, self.strategy, &self.options)?;
        if let Some(n) = self.log_every {
            cfg.log_every = n;
        }
        Ok(cfg)
    }

    /// Run it, writing the log if one is asked for.
    pub fn run(&self) -> Result<Summary, Error> {
        let cfg = self.config()?;
        let mut log = self.log.as_deref().map(McapLog::create).transpose()?;
        let summary = run(&cfg, log.as_mut())?;
        if let Some(log) = log {
            log.finish()?;
        }
        Ok(summary)
    }
}
