//! A learner's config struct as command-line flags: `--field value` for each field the
//! struct's `clap::Args` derive declares, applied over a base config (the defaults, or a
//! preset) so that only the flags given on the command line change it. The config struct
//! is thus the CLI, the library's config and the saved `config.txt` at once.

use std::marker::PhantomData;

use clap::parser::ValueSource;
use clap::{ArgMatches, Args, Command, FromArgMatches};

/// The flags of config type `T`, kept as parsed so they can be applied over any base.
/// With `SHOW_DEFAULTS`, `--help` shows each field's value in `T::default()`.
#[derive(Debug, Clone)]
pub struct Overrides<T, const SHOW_DEFAULTS: bool = true> {
    /// `None`: no command line (the bundled defaults of the main job).
    matches: Option<ArgMatches>,
    _config: PhantomData<T>,
}

impl<T, const D: bool> Default for Overrides<T, D> {
    fn default() -> Self {
        Overrides {
            matches: None,
            _config: PhantomData,
        }
    }
}

impl<T, const D: bool> Overrides<T, D>
where
    T: Args + FromArgMatches + serde::Serialize + Default,
{
    /// `base` with every flag given on the command line applied.
    pub fn apply(&self, mut base: T) -> Result<T, clap::Error> {
        if let Some(m) = &self.matches {
            base.update_from_arg_matches(m)?;
        }
        Ok(base)
    }

    /// The config's defaults with the flags applied.
    pub fn config(&self) -> Result<T, clap::Error> {
        self.apply(T::default())
    }

    /// The flags given on the command line (`--name` spellings), in the config's field order.
    pub fn given(&self) -> Vec<String> {
        let Some(matches) = &self.matches else {
            return Vec::new();
        };
        T::augment_args_for_update(Command::new("probe"))
            .get_arguments()
            .filter(|a| {
                matches
                    .try_contains_id(a.get_id().as_str())
                    .unwrap_or(false)
                    && matches.value_source(a.get_id().as_str()) == Some(ValueSource::CommandLine)
            })
            .map(|a| format!("--{}", a.get_long().unwrap_or(a.get_id().as_str())))
            .collect()
    }
}

impl<T: Args, const D: bool> FromArgMatches for Overrides<T, D> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        Ok(Overrides {
            matches: Some(matches.clone()),
            _config: PhantomData,
        })
    }
    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        self.matches = Some(matches.clone());
        Ok(())
    }
}

impl<T: Args + serde::Serialize + Default, const D: bool> Args for Overrides<T, D> {
    fn augment_args(cmd: Command) -> Command {
        // The "for update" flags: none is required, none has a clap default, so a field
        // changes only when its flag is given.
        let cmd = T::augment_args_for_update(cmd);
        if !D {
            return cmd;
        }
        let defaults = toml::Table::try_from(T::default()).unwrap_or_default();
        cmd.mut_args(|arg| {
            let shown = defaults.get(arg.get_id().as_str()).map(|v| match v {
                toml::Value::String(s) => s.clone(),
                toml::Value::Array(items) => items
                    .iter()
                    .map(|i| i.to_string().trim_matches('"').to_owned())
                    .collect::<Vec<_>>()
                    .join(","),
                other => other.to_string(),
            });
            match (shown, arg.get_help().map(ToString::to_string)) {
                (Some(v), Some(help)) => arg.help(format!("{help} [default: {v}]")),
                _ => arg,
            }
        })
    }
    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

/// The flags of two config types on one command line (`rl train`: PPO's and the
/// off-policy learners'), a flag both declare appearing once, each under a help heading
/// that says whose it is. [`MergedOverrides::first`] and [`MergedOverrides::second`] apply
/// them to either config; [`MergedOverrides::foreign`] names the flags a config lacks.
#[derive(Debug, Clone)]
pub struct MergedOverrides<A, B> {
    matches: Option<ArgMatches>,
    _configs: PhantomData<(A, B)>,
}

/// Help headings of [`MergedOverrides`]: (both, only the first, only the second).
pub trait MergedHeadings {
    /// The three headings.
    const HEADINGS: [&'static str; 3];
    /// What the two configs are called where a shared flag's help tells both meanings.
    const NAMES: [&'static str; 2];
}

impl<A, B> Default for MergedOverrides<A, B> {
    fn default() -> Self {
        MergedOverrides {
            matches: None,
            _configs: PhantomData,
        }
    }
}

fn ids_of<T: Args>() -> Vec<String> {
    T::augment_args_for_update(Command::new("probe"))
        .get_arguments()
        .map(|a| a.get_id().to_string())
        .collect()
}

impl<A, B> MergedOverrides<A, B>
where
    A: Args + FromArgMatches + serde::Serialize + Default,
    B: Args + FromArgMatches + serde::Serialize + Default,
{
    /// The flags as the first config's overrides.
    pub fn first(&self) -> Overrides<A, false> {
        Overrides {
            matches: self.matches.clone(),
            _config: PhantomData,
        }
    }

    /// The flags as the second config's overrides.
    pub fn second(&self) -> Overrides<B, false> {
        Overrides {
            matches: self.matches.clone(),
            _config: PhantomData,
        }
    }

    /// The flags given on the command line that config `T` (one of the two) does not have.
    pub fn foreign<T: Args>(&self) -> Vec<String> {
        let Some(m) = &self.matches else {
            return Vec::new();
        };
        let own = ids_of::<T>();
        let mut all = ids_of::<A>();
        all.extend(ids_of::<B>());
        all.sort();
        all.dedup();
        all.into_iter()
            .filter(|id| !own.contains(id))
            .filter(|id| {
                m.try_contains_id(id).unwrap_or(false)
                    && m.value_source(id) == Some(ValueSource::CommandLine)
            })
            .map(|id| format!("--{}", id.replace('_', "-")))
            .collect()
    }
}

impl<A, B> FromArgMatches for MergedOverrides<A, B> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        Ok(MergedOverrides {
            matches: Some(matches.clone()),
            _configs: PhantomData,
        })
    }
    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        self.matches = Some(matches.clone());
        Ok(())
    }
}

impl<A: Args, B: Args> Args for MergedOverrides<A, B>
where
    (A, B): MergedHeadings,
{
    fn augment_args(cmd: Command) -> Command {
        let [both, only_a, only_b] = <(A, B) as MergedHeadings>::HEADINGS;
        let a = ids_of::<A>();
        let mut cmd = cmd;
        let firsts: Vec<clap::Arg> = A::augment_args_for_update(Command::new("a"))
            .get_arguments()
            .cloned()
            .collect();
        let seconds: Vec<clap::Arg> = B::augment_args_for_update(Command::new("b"))
            .get_arguments()
            .cloned()
            .collect();
        for arg in firsts {
            let id = arg.get_id().to_string();
            let arg = match seconds.iter().find(|o| o.get_id() == id.as_str()) {
                None => arg.help_heading(only_a),
                Some(other) => {
                    // One flag, two meanings where the docs differ: say both.
                    let (ha, hb) = (
                        arg.get_help().map(ToString::to_string).unwrap_or_default(),
                        other
                            .get_help()
                            .map(ToString::to_string)
                            .unwrap_or_default(),
                    );
                    let help = if ha == hb {
                        ha
                    } else {
                        let [na, nb] = <(A, B) as MergedHeadings>::NAMES;
                        format!("{na}: {ha}; {nb}: {hb}")
                    };
                    arg.help(help).help_heading(both)
                }
            };
            cmd = cmd.arg(arg);
        }
        for arg in seconds {
            if !a.contains(&arg.get_id().to_string()) {
                cmd = cmd.arg(arg.help_heading(only_b));
            }
        }
        cmd
    }
    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}
