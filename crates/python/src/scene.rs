//! Scene files and dicts, read and resolved exactly as the command line reads them
//! (`tetcloud_cli::scene`): a path is `scene::load`ed, a dict becomes the same TOML value tree
//! and goes through the same `serde` structs (unknown keys are errors naming the key), and
//! `SceneFile::resolve` fills in the data-dependent defaults.

use std::path::PathBuf;

use anyhow::Context;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyInt, PyList, PyString, PyTuple};
use serde::Deserialize;
use tetcloud_cli::scene::{self, SceneFile};

use crate::error::{value, ToPy};

/// A scene as given, with the words error messages put it in ("in scene file X").
pub struct GivenScene {
    /// The parsed file or dict.
    pub file: SceneFile,
    /// `in scene file PATH`, `in the scene dict` or `in the default scene`.
    pub context: String,
}

/// `obj` (a TOML value tree from a dict, list, number, string or bool) as TOML.
fn to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let name: String = k
                .extract()
                .map_err(|_| value(format!("scene{key}: keys must be strings, found {k}")))?;
            let sub = to_toml(&v, &format!("{key}.{name}"))?;
            table.insert(name, sub);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    let numpy_like = obj.hasattr("tolist")? && obj.hasattr("ndim")?;
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() || numpy_like {
        let seq = if numpy_like {
            obj.call_method0("tolist")?
        } else {
            obj.clone()
        };
        if !(seq.is_instance_of::<PyList>() || seq.is_instance_of::<PyTuple>()) {
            return to_toml(&seq, key);
        }
        let mut out = Vec::new();
        for (i, item) in seq.try_iter()?.enumerate() {
            out.push(to_toml(&item?, &format!("{key}[{i}]"))?);
        }
        return Ok(toml::Value::Array(out));
    }
    if obj.is_instance_of::<PyInt>() || obj.hasattr("__index__")? {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
    }
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(value(format!(
        "scene{key}: expected a dict, list, number, string or bool, found {}",
        obj.get_type().name()?
    )))
}

/// The scene argument of `render`: None (defaults), a path to a TOML file, or a dict with the
/// file's structure.
///
/// # Errors
/// `OSError` when the file cannot be read; `ValueError` for an invalid scene.
pub fn given(obj: Option<&Bound<'_, PyAny>>) -> PyResult<GivenScene> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(GivenScene {
            file: SceneFile::default(),
            context: "in the default scene".into(),
        });
    };
    if let Ok(d) = obj.cast::<PyDict>() {
        let tree = to_toml(d.as_any(), "")?;
        let file = SceneFile::deserialize(tree).map_err(|e| {
            let text = e.to_string();
            value(format!(
                "in the scene dict: {}",
                text.split_whitespace().collect::<Vec<_>>().join(" ")
            ))
        })?;
        return Ok(GivenScene {
            file,
            context: "in the scene dict".into(),
        });
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        value(format!(
            "scene: expected a dict or the path of a scene file (TOML), found {}",
            obj.get_type()
                .name()
                .map_or_else(|_| "an object".into(), |n| n.to_string())
        ))
    })?;
    let file = scene::load(&path).py()?;
    Ok(GivenScene {
        file,
        context: format!("in scene file {}", path.display()),
    })
}

impl GivenScene {
    /// Applies the call's `width`, `height` and `samples` (they override the scene's, as
    /// `--samples` does on the command line), then checks what does not depend on the data.
    ///
    /// # Errors
    /// `ValueError` naming the key.
    pub fn with_overrides(
        mut self,
        width: Option<u32>,
        height: Option<u32>,
        samples: Option<i64>,
    ) -> PyResult<Self> {
        if width.is_some() || height.is_some() || samples.is_some() {
            let cam = self.file.camera.get_or_insert_with(Default::default);
            if let Some(w) = width {
                cam.width = Some(w);
            }
            if let Some(h) = height {
                cam.height = Some(h);
            }
            if let Some(s) = samples {
                cam.samples = Some(s);
            }
        }
        self.file
            .check()
            .with_context(|| self.context.clone())
            .py()?;
        Ok(self)
    }
}
