/// An elementwise activation function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// y = x.
    #[serde(alias = "linear")]
    Identity,
    /// y = 1 / (1 + e^−x).
    Sigmoid,
    /// y = tanh x.
    Tanh,
    /// y = max(0, x).
    Relu,
}

impl std::str::FromStr for Activation {
    type Err = String;
    fn from_str(s: &str) -> Result<Activation, String> {
        Activation::parse(s).ok_or_else(|| {
            format!("unknown activation '{s}' (expected identity, sigmoid, tanh or relu)")
        })
    }
}

impl Activation {
    /// The name used in configs.
    pub fn as_str(self) -> &'static str {
        match self {
            Activation::Identity => "identity",
            Activation::Sigmoid => "sigmoid",
            Activation::Tanh => "tanh",
            Activation::Relu => "relu",
        }
    }

    /// Parse a config name.
    pub fn parse(s: &str) -> Option<Activation> {
        Some(match s {
            "identity" | "linear" => Activation::Identity,
            "sigmoid" => Activation::Sigmoid,
            "tanh" => Activation::Tanh,
            "relu" => Activation::Relu,
            _ => return None,
        })
    }

    /// Apply in place.
    pub fn apply(self, x: &mut [f32]) {
        match self {
            Activation::Identity => {}
            Activation::Sigmoid => crate::wide::sigmoid(x),
            Activation::Tanh => crate::wide::tanh(x),
            Activation::Relu => x.iter_mut().for_each(|v| *v = v.max(0.0)),
        }
    }

    /// Multiply `grad` by the derivative, given the activation's output `y`.
    pub fn backprop(self, y: &[f32], grad: &mut [f32]) {
        match self {
            Activation::Identity => {}
            Activation::Sigmoid => grad
                .iter_mut()
                .zip(y)
                .for_each(|(g, y)| *g *= y * (1.0 - y)),
            Activation::Tanh => crate::wide::tanh_backprop(y, grad),
            // A select, not a branch, so the loop vectorises.
            Activation::Relu => grad
                .iter_mut()
                .zip(y)
                .for_each(|(g, y)| *g = if *y > 0.0 { *g } else { 0.0 }),
        }
    }
}
