//! FMI 2.0 FMUs: Model Exchange and Co-Simulation in one archive.
//!
//! An FMU is a ZIP file holding `modelDescription.xml` ([`description`]), the C sources
//! (`sources/`: the C backend's `NAME.h` and `NAME.c` and the FMI glue `NAME_fmi2.c`, see
//! [`glue`]), and the shared library compiled from them with the system C compiler
//! (`binaries/linux64/NAME.so`). The archive is assembled in memory and written
//! atomically; nothing is written when the compiler is missing or fails.

pub mod compile;
pub mod description;
pub mod glue;
pub mod variables;
pub mod zip;

use std::path::Path;

use super::{atomic, c_source, ExportError};
use crate::kernel::KernelDesc;

pub use compile::Options;

/// What was written.
#[derive(Clone, Debug)]
pub struct Built {
    /// Size of the FMU file, bytes.
    pub bytes: usize,
    /// Every archive entry and its size, bytes.
    pub entries: Vec<(String, usize)>,
    /// The GUID in the model description.
    pub guid: String,
}

/// The FMU's model identifier: the C name of the model (also the library's file name).
pub fn model_identifier(d: &KernelDesc) -> String {
    crate::backend::c::Names::new(&d.layout).lower
}

/// Build the FMU of a model in memory: `(archive bytes, what it holds)`.
pub fn package(d: &KernelDesc, opts: &Options) -> Result<(Vec<u8>, Built), ExportError> {
    let vars = variables::Variables::new(d).map_err(ExportError::Model)?;
    let c = c_source(d);
    let id = model_identifier(d);
    let glue_file = format!("{id}_fmi2.c");
    let sources = vec![c.source_file(), glue_file.clone()];
    let (xml, guid) = description::description(d, &vars, &sources);
    let glue = glue::source(d, &vars, &guid);
    let platform = compile::platform()?;
    let library = compile::shared_library(
        opts,
        &id,
        &[
            (c.header_file(), c.header.as_str()),
            (c.source_file(), c.source.as_str()),
            (glue_file.clone(), glue.as_str()),
        ],
        &[c.source_file(), glue_file.clone()],
    )?;
    let files: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), xml.as_bytes()),
        (
            format!("binaries/{}/{id}.{}", platform.dir, platform.extension),
            &library,
        ),
        (format!("sources/{}", c.header_file()), c.header.as_bytes()),
        (format!("sources/{}", c.source_file()), c.source.as_bytes()),
        (format!("sources/{glue_file}"), glue.as_bytes()),
    ];
    let mut z = zip::Zip::new();
    for (name, data) in &files {
        z.add(name, data)
            .map_err(|e| ExportError::Model(format!("{e:?}")))?;
    }
    let bytes = z
        .finish()
        .map_err(|e| ExportError::Model(format!("{e:?}")))?;
    let built = Built {
        bytes: bytes.len(),
        entries: files.iter().map(|(n, d)| (n.clone(), d.len())).collect(),
        guid,
    };
    Ok((bytes, built))
}

/// Build the FMU of a model and write it to `path` atomically.
pub fn write(d: &KernelDesc, path: &Path, opts: &Options) -> Result<Built, ExportError> {
    let (bytes, built) = package(d, opts)?;
    atomic::write(path, &bytes).map_err(|e| ExportError::io(path, e))?;
    Ok(built)
}
