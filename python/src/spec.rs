//! Configurations from Python: a TOML document (`str`), a `dict` of the same tables, or
//! `None` for the Rust defaults.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde::de::DeserializeOwned;

use crate::error::{Error, to_py};

/// `T` from `config`: TOML text, a `dict` (read as the same tables), or `None` for
/// `T::default()`. Unknown keys and bad values are `sea_impedance.Error`s with the reader's
/// message.
pub fn parse<T: DeserializeOwned + Default>(config: Option<&Bound<'_, PyAny>>) -> PyResult<T> {
    let Some(config) = config.filter(|c| !c.is_none()) else {
        return Ok(T::default());
    };
    if let Ok(text) = config.cast::<PyString>() {
        return toml::from_str(&text.to_cow()?)
            .map_err(|e| to_py(e.to_string().trim_end().replace('\n', " ")));
    }
    if config.cast::<PyDict>().is_ok() {
        // The dict as JSON (its values must be what JSON holds), read by the same serde
        // definitions as the TOML.
        let json = config
            .py()
            .import("json")?
            .call_method1("dumps", (config,))?;
        return serde_json::from_str(&json.cast::<PyString>()?.to_cow()?).map_err(to_py);
    }
    Err(Error::new_err(format!(
        "a configuration is a TOML string, a dict or None, not {}",
        config.get_type().name()?
    )))
}
