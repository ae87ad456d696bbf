//! One `key=value` config entry being parsed, with the errors that name it.

use crate::{EnvError, RenderMode};

/// A config value of env `env` under `key`, as text.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ConfigValue<'a> {
    pub env: &'a str,
    pub key: &'a str,
    pub value: &'a str,
}

impl ConfigValue<'_> {
    /// The error for this entry.
    pub fn bad(&self, why: &str) -> EnvError {
        EnvError::BadConfigValue {
            env: self.env.to_owned(),
            key: self.key.to_owned(),
            value: self.value.to_owned(),
            why: why.to_owned(),
        }
    }

    /// A finite number > 0.
    pub fn positive_number(&self) -> Result<f64, EnvError> {
        self.value
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| self.bad("expected a positive number"))
    }

    /// An integer > 0.
    pub fn positive_count(&self) -> Result<usize, EnvError> {
        self.value
            .parse::<usize>()
            .ok()
            .filter(|v| *v > 0)
            .ok_or_else(|| self.bad("expected a positive integer"))
    }

    /// `true` or `false`.
    pub fn boolean(&self) -> Result<bool, EnvError> {
        self.value
            .parse::<bool>()
            .map_err(|_| self.bad("expected true or false"))
    }

    /// An image side in pixels: 1 to 4096.
    pub fn image_size(&self) -> Result<usize, EnvError> {
        let n = self.positive_count()?;
        if n > 4096 {
            return Err(self.bad("at most 4096 pixels"));
        }
        Ok(n)
    }

    /// `none` or `rgb_array`.
    pub fn render_mode(&self) -> Result<RenderMode, EnvError> {
        match self.value {
            "none" => Ok(RenderMode::None),
            "rgb_array" => Ok(RenderMode::RgbArray),
            _ => Err(self.bad("expected none or rgb_array")),
        }
    }
}
