//! FMI 2.0 FMUs: Model Exchange and Co-Simulation in one archive.
//!
//! An FMU is a ZIP file holding `modelDescription.xml` ([`description`]), the C sources
//! (`sources/`: the C backend's `NAME.h` and `NAME.c` with [`GLIBC_COMPAT`] appended, and
//! the FMI glue `NAME_fmi2.c`, see [`glue`]; listed in the description, so that a tool can
//! build them), and the shared libraries compiled from them ([`compile`]):
//! `binaries/linux64/NAME.so` with the system C compiler, loadable on glibc 2.2.5 and
//! later, and `binaries/win64/NAME.dll` with MinGW-w64 when it is installed. The archive is
//! assembled in memory and written atomically; nothing is written when a compiler fails.

pub mod compile;
pub mod description;
pub mod glue;
pub mod variables;
pub mod zip;

use std::path::Path;

use super::{atomic, c_source, ExportError};
use crate::kernel::KernelDesc;

pub use compile::{Options, Platform};

/// Appended to the model's C source in an FMU: compiled with `-DVDYN_OLD_GLIBC` (as the
/// `linux64` binary is, see [`Platform::native`]) on x86-64 glibc, the libm functions glibc
/// 2.29 gave new symbol versions bind to their first (2.2.5) versions, so the binary loads
/// on any x86-64 glibc, not only on 2.29 and later. The functions compute the same values;
/// 2.29 dropped only their SVID error handling (`matherr`). Without the macro (a tool
/// rebuilding the FMU from its sources, e.g. FMPy's CMake build, which links no `-lm`) the
/// build machine's versions are used.
pub const GLIBC_COMPAT: &str = "
/* Portability of the FMU's linux64 binary (added by vdyn's FMU export, which compiles it
   with -DVDYN_OLD_GLIBC -lm): bind the libm functions glibc 2.29 gave new symbol versions
   to their first ones, so that the library loads on any x86-64 glibc. Same values: 2.29
   dropped only their SVID error handling. */
#if defined(VDYN_OLD_GLIBC) && defined(__GLIBC__) && defined(__x86_64__)
__asm__(\".symver exp,exp@GLIBC_2.2.5\");
__asm__(\".symver log,log@GLIBC_2.2.5\");
__asm__(\".symver pow,pow@GLIBC_2.2.5\");
__asm__(\".symver exp2,exp2@GLIBC_2.2.5\");
__asm__(\".symver log2,log2@GLIBC_2.2.5\");
#endif
";

/// What was written.
#[derive(Clone, Debug)]
pub struct Built {
    /// Size of the FMU file, bytes.
    pub bytes: usize,
    /// Every archive entry and its size, bytes.
    pub entries: Vec<(String, usize)>,
    /// The GUID in the model description.
    pub guid: String,
    /// The platforms it holds binaries for (`linux64`, `win64`).
    pub platforms: Vec<String>,
    /// The platforms left out, each with why (e.g. its compiler is not installed).
    pub skipped: Vec<String>,
}

/// The FMU's model identifier: the C name of the model (also the library's file name).
pub fn model_identifier(d: &KernelDesc) -> String {
    crate::backend::c::Names::new(&d.layout).lower
}

/// Build the FMU of a model in memory: `(archive bytes, what it holds)`.
pub fn package(d: &KernelDesc, opts: &Options) -> Result<(Vec<u8>, Built), ExportError> {
    let vars = variables::Variables::new(d).map_err(ExportError::Model)?;
    let c = c_source(d);
    let source = format!("{}{GLIBC_COMPAT}", c.source);
    let id = model_identifier(d);
    let glue_file = format!("{id}_fmi2.c");
    let sources = vec![c.source_file(), glue_file.clone()];
    let (xml, guid) = description::description(d, &vars, &sources);
    let glue = glue::source(d, &vars, &guid);
    let mut platforms = vec![Platform::native(opts)?];
    let mut skipped = Vec::new();
    match &opts.win64_compiler {
        Some(cc) if compile::available(cc) => platforms.push(Platform::win64(cc)),
        Some(cc) => skipped.push(format!(
            "win64: `{cc}` is not installed (Debian: the `gcc-mingw-w64-x86-64` package)"
        )),
        None => skipped.push("win64: no cross compiler asked for ($VDYN_WIN64_CC is empty)".into()),
    }
    let written = [
        (c.header_file(), c.header.as_str()),
        (c.source_file(), source.as_str()),
        (glue_file.clone(), glue.as_str()),
    ];
    let mut binaries = Vec::new();
    for p in &platforms {
        let library = compile::shared_library(p, &id, &written, &sources)?;
        binaries.push((format!("binaries/{}/{id}.{}", p.dir, p.extension), library));
    }
    let mut files: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    files.extend(binaries.iter().map(|(n, b)| (n.clone(), b.as_slice())));
    files.extend(
        written
            .iter()
            .map(|(n, text)| (format!("sources/{n}"), text.as_bytes())),
    );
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
        platforms: platforms.iter().map(|p| p.dir.to_string()).collect(),
        skipped,
    };
    Ok((bytes, built))
}

/// Build the FMU of a model and write it to `path` atomically.
pub fn write(d: &KernelDesc, path: &Path, opts: &Options) -> Result<Built, ExportError> {
    let (bytes, built) = package(d, opts)?;
    atomic::write(path, &bytes).map_err(|e| ExportError::io(path, e))?;
    Ok(built)
}
