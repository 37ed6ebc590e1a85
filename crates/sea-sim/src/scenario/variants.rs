//! The variants of a scenario: model-based or NN law, literal or consistent form, with the
//! paper's task-level SEA, without SEA, or with one SEA per joint; named
//! `<law>-<form>-<sea|rigid|joint-sea>`, e.g. `model-consistent-sea`. The eight paper variants
//! come first; the joint-SEA plant runs the consistent form only (the literal A9 is defined
//! for the task-level SEA alone, [`docs/math.md`](impedance_ctrl::math) §3.1).

use std::fmt;

use impedance_ctrl::Form;
use serde::{Deserialize, Serialize};

/// Where the link compensation `h = M Ȧ + C A + G` comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Law {
    /// The known model (the paper's (14)).
    Model,
    /// The adaptive RBF network (the paper's (16)–(18)).
    Nn,
}

/// What drives the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actuation {
    /// The paper plant: a task-level SEA.
    Sea,
    /// The rigid arm ("without SEA"), commanded through `Jᵀ τ`.
    Rigid,
    /// One SEA per joint (`sea_dynamics::JointSeaPlant`), the `[joint_sea]` table; the command
    /// is the motor torque.
    JointSea,
}

/// One variant of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    /// The law.
    pub law: Law,
    /// The form of the law.
    pub form: Form,
    /// The actuator.
    pub actuation: Actuation,
}

impl Variant {
    /// All ten variants, in the order runs and reports list them: the paper's eight
    /// (`{model, nn} × {consistent, literal} × {sea, rigid}`), then
    /// `{model, nn}-consistent-joint-sea`.
    pub fn all() -> [Variant; 10] {
        let mut out = [Variant {
            law: Law::Model,
            form: Form::Consistent,
            actuation: Actuation::Sea,
        }; 10];
        let mut i = 0;
        for law in [Law::Model, Law::Nn] {
            for form in [Form::Consistent, Form::Literal] {
                for actuation in [Actuation::Sea, Actuation::Rigid] {
                    out[i] = Variant {
                        law,
                        form,
                        actuation,
                    };
                    i += 1;
                }
            }
        }
        for law in [Law::Model, Law::Nn] {
            out[i] = Variant {
                law,
                form: Form::Consistent,
                actuation: Actuation::JointSea,
            };
            i += 1;
        }
        out
    }

    /// The variant named `name`, or `None`.
    pub fn from_name(name: &str) -> Option<Variant> {
        Self::all().into_iter().find(|v| v.to_string() == name)
    }

    /// The variants `names` names, in that order; all ten when `names` is empty.
    pub fn select(names: &[String]) -> Result<Vec<Variant>, super::ScenarioError> {
        if names.is_empty() {
            return Ok(Self::all().to_vec());
        }
        names
            .iter()
            .map(|n| {
                Self::from_name(n)
                    .ok_or_else(|| super::ScenarioError::UnknownVariant { name: n.clone() })
            })
            .collect()
    }

    /// The valid names, comma-separated (for error messages).
    pub fn valid_names() -> String {
        Self::all().map(|v| v.to_string()).join(", ")
    }

    /// `"model"` or `"nn"`.
    pub fn law_name(&self) -> &'static str {
        match self.law {
            Law::Model => "model",
            Law::Nn => "nn",
        }
    }

    /// `"consistent"` or `"literal"`.
    pub fn form_name(&self) -> &'static str {
        match self.form {
            Form::Consistent => "consistent",
            Form::Literal => "literal",
        }
    }

    /// Whether the variant drives an SEA (task-level or per joint).
    pub fn sea(&self) -> bool {
        self.actuation != Actuation::Rigid
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let act = match self.actuation {
            Actuation::Sea => "sea",
            Actuation::Rigid => "rigid",
            Actuation::JointSea => "joint-sea",
        };
        write!(f, "{}-{}-{act}", self.law_name(), self.form_name())
    }
}
