//! `vdyn export` end to end: the FMUs of the quarter car and the air vehicle pass FMPy's
//! validation; the air vehicle's FMU, simulated by FMPy (Model Exchange with FMPy's own
//! solver, and Co-Simulation) on the road of a `vdyn simulate` run, gives that run's tire
//! forces within 0.1 % of their standard deviation; a spec that fails to generate writes
//! nothing. The FMU is portable: its linux64 binary loads on glibc 2.17 and later, its win64
//! DLL exports every FMI 2.0 function, its units have base units, its road offsets are
//! read-only parameters, and with its binaries removed it is rebuilt from its own sources
//! (by FMPy, with CMake) and simulates to the same result.

use std::path::{Path, PathBuf};
use std::process::Command;

use vdyn_model::ModelAbi;
use vdyn_sim::{build_params, ramp};
use vdyn_study::{ScenarioKey, StudyConfig, AIR_MODEL};
use vdyn_tests::embed::{fmpy_python, workspace};

/// A `vdyn simulate` run: road class C with a 1 s fade-in and a 2 s transient.
struct Scenario {
    name: &'static str,
    speed_kmh: f64,
    /// Road length = distance recorded, m.
    length_m: f64,
    /// The road's wavenumber band, cycles/m.
    band: (f64, f64),
    /// The FMI interfaces checked on it.
    kinds: &'static [&'static str],
}

/// The study's road (class C, its band 0.011-2.83 cycles/m) at 90 km/h: content up to 71 Hz.
/// Model Exchange only: a Co-Simulation FMU sees its inputs at communication points only,
/// and at a 1 ms step it extrapolates this road's rates too far (4.6 % of the tire-force
/// standard deviation measured).
const STUDY_ROAD: Scenario = Scenario {
    name: "study_road",
    speed_kmh: 90.0,
    length_m: 100.0,
    band: (0.011, 2.83),
    kinds: &["ModelExchange"],
};

/// A long-wave road (0.05-0.5 cycles/m) at 36 km/h: content up to 5 Hz, which a 1 ms
/// communication step resolves.
const LONG_WAVE_ROAD: Scenario = Scenario {
    name: "long_wave_road",
    speed_kmh: 36.0,
    length_m: 40.0,
    band: (0.05, 0.5),
    kinds: &["ModelExchange", "CoSimulation"],
};

const ROAD: &str = "C";
const RAMP_S: f64 = 1.0;
const TRANSIENT_S: f64 = 2.0;
/// The step of `vdyn simulate` (RK4), the FMU's Co-Simulation step and the recording interval.
const DT: f64 = 1e-3;
/// The spacing of the road table fed to FMPy.
const TABLE_DT: f64 = 2.5e-4;

fn vdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr)
}

fn export_fmu(model: &str, dir: &Path) -> PathBuf {
    let path = dir.join(format!("{model}.fmu"));
    ok(vdyn()
        .args(["export", "--model", model, "--lang", "fmu", "--out"])
        .arg(&path));
    path
}

fn fmu_check() -> Command {
    let mut c = Command::new(fmpy_python());
    c.arg(workspace().join("tests/python/fmu_check.py"));
    c
}

/// Every function of FMI 2.0 Model Exchange and Co-Simulation.
const FMI2_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The FMU's files, extracted into `dir` (by Python's zipfile, through FMPy's interpreter).
fn extract(fmu: &Path, dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
    ok(Command::new(fmpy_python())
        .args([
            "-c",
            "import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])",
        ])
        .arg(fmu)
        .arg(dir));
}

/// The highest `GLIBC_x.y.z` version `lib` needs, from its dynamic symbol table.
fn glibc_needed(lib: &Path) -> Vec<u32> {
    let table = ok(Command::new("objdump").arg("-T").arg(lib));
    table
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter_map(|w| w.strip_prefix("GLIBC_"))
        .filter_map(|v| v.split('.').map(|p| p.parse::<u32>().ok()).collect())
        .max()
        .unwrap_or_default()
}

/// The air vehicle's FMU exported into scratch directory `name`: the FMU, the directory it
/// is extracted into, and its model description.
fn extracted_air_fmu(name: &str) -> (PathBuf, PathBuf, String) {
    let dir = scratch(name);
    let fmu = export_fmu(AIR_MODEL, &dir);
    let files = dir.join("files");
    extract(&fmu, &files);
    let xml = std::fs::read_to_string(files.join("modelDescription.xml")).unwrap();
    (fmu, files, xml)
}

#[test]
fn the_fmu_holds_sources_and_binaries_for_linux_and_windows() {
    let (_, files, xml) = extracted_air_fmu("fmu_platforms");
    let id = AIR_MODEL;
    for source in [format!("{id}.c"), format!("{id}_fmi2.c")] {
        assert!(files.join("sources").join(&source).is_file(), "{source}");
        assert!(
            xml.contains(&format!("<File name=\"{source}\"/>")),
            "{source} not listed"
        );
    }
    assert!(files.join(format!("sources/{id}.h")).is_file());

    let so = files.join(format!("binaries/linux64/{id}.so"));
    let needed = glibc_needed(&so);
    eprintln!("linux64: needs glibc {needed:?}");
    assert!(
        !needed.is_empty() && needed <= vec![2, 17],
        "needs glibc {needed:?}"
    );

    let dll = files.join(format!("binaries/win64/{id}.dll"));
    assert!(
        dll.is_file(),
        "no win64 binary (is gcc-mingw-w64-x86-64 installed?)"
    );
    let exports = ok(Command::new("x86_64-w64-mingw32-objdump")
        .arg("-p")
        .arg(&dll));
    let missing: Vec<&&str> = FMI2_FUNCTIONS
        .iter()
        .filter(|f| !exports.split_whitespace().any(|w| w == **f))
        .collect();
    assert!(missing.is_empty(), "win64 DLL does not export {missing:?}");
    // It needs the system's C runtime only, no MinGW DLL.
    let needs: Vec<&str> = exports
        .lines()
        .filter_map(|l| l.trim().strip_prefix("DLL Name: "))
        .collect();
    eprintln!(
        "win64: exports all {} FMI 2.0 functions; needs {needs:?}",
        FMI2_FUNCTIONS.len()
    );
    for dll in &needs {
        let dll = dll.to_ascii_lowercase();
        assert!(
            dll == "kernel32.dll" || dll == "msvcrt.dll" || dll.starts_with("api-ms-win-crt-"),
            "needs {dll}"
        );
    }
}

#[test]
fn units_have_base_units_and_road_offsets_are_read_only_parameters() {
    let (fmu, _, xml) = extracted_air_fmu("fmu_units_offsets");
    assert!(
        xml.contains("<Unit name=\"N/m\">\n      <BaseUnit kg=\"1\" s=\"-2\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<Unit name=\"kg*m^2\">\n      <BaseUnit kg=\"1\" m=\"2\"/>"),
        "{xml}"
    );
    let model = &vdyn_kernels::tractor_semitrailer_air::ABI;
    let p = build_params(model, &[]).unwrap();
    let mut expected = vec![0.0; model.n_road];
    model.road_offsets(p.values(), &mut expected).unwrap();
    let out = ok(fmu_check().arg("offsets").arg(&fmu));
    let got: Vec<(String, f64)> = out
        .lines()
        .filter_map(|l| {
            let (name, v) = l.split_once(' ')?;
            Some((name.to_string(), v.parse().ok()?))
        })
        .collect();
    assert_eq!(got.len(), model.n_road, "{out}");
    for ((name, v), e) in got.iter().zip(&expected) {
        assert_eq!(v, e, "{name}");
        let decl = xml
            .split("<ScalarVariable ")
            .find(|d| d.contains(&format!("name=\"{name}\"")))
            .unwrap_or_else(|| panic!("{name} not declared"));
        assert!(decl.contains("causality=\"calculatedParameter\""), "{decl}");
        assert!(decl.contains("behind the front axle"), "{decl}");
    }
    assert!(expected.iter().any(|&o| o > 5.0), "{expected:?}");
}

#[test]
fn the_fmu_rebuilt_from_its_sources_gives_the_same_result() {
    let dir = scratch("fmu_rebuild");
    let fmu = export_fmu(AIR_MODEL, &dir);
    let rebuilt = dir.join("rebuilt");
    let out = ok(fmu_check().arg("rebuild").arg(&fmu).arg(&rebuilt));
    assert!(
        out.contains(&format!("binaries/linux64/{AIR_MODEL}.so")),
        "{out}"
    );
    let scenario = Scenario {
        kinds: &["ModelExchange"],
        ..LONG_WAVE_ROAD
    };
    for (kind, worst) in agreement(&scenario, &rebuilt, &dir) {
        eprintln!(
            "rebuilt FMU {kind}: worst tire force {:.4} % of its sd",
            100.0 * worst
        );
        assert!(worst < 1e-3, "rebuilt FMU {kind}: {:.4} %", 100.0 * worst);
    }
}

#[test]
fn fmus_of_the_quarter_car_and_the_air_vehicle_validate() {
    let dir = scratch("fmu_validate");
    let fmus = ["quarter_car", AIR_MODEL].map(|m| export_fmu(m, &dir));
    for f in &fmus {
        let size = std::fs::metadata(f).unwrap().len();
        eprintln!("{}: {size} bytes", f.display());
    }
    let out = ok(fmu_check().arg("validate").args(&fmus));
    assert_eq!(out.matches(": valid").count(), 2, "{out}");
}

/// `(verdict, seconds)` of one Co-Simulation `fmi2DoStep` of `h` seconds.
fn do_step(fmu: &Path, h: &str) -> (String, f64) {
    let out = ok(fmu_check().arg("dostep").arg(fmu).arg(h));
    // The FMU's log messages come first.
    let line = out
        .lines()
        .find(|l| l.starts_with("ok ") || l.starts_with("refused "))
        .unwrap_or_else(|| panic!("no verdict in:\n{out}"));
    let mut words = line.split_whitespace();
    let verdict = words.next().unwrap_or_default().to_string();
    let seconds = words
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN);
    (verdict, seconds)
}

#[test]
fn a_co_simulation_step_does_bounded_work_for_any_size() {
    let dir = scratch("fmu_dostep");
    let fmu = export_fmu(AIR_MODEL, &dir);
    // 10^6 s at cs.step = 1 ms would be 10^9 RK4 steps: refused at once.
    let (verdict, seconds) = do_step(&fmu, "1e6");
    eprintln!("fmi2DoStep(0, 1e6): {verdict} in {seconds:.4} s");
    assert_eq!(verdict, "refused");
    // A generous bound: a regression to running the steps takes minutes.
    assert!(seconds < 10.0, "{seconds} s");
    // The largest step it takes, 100 s (10^5 steps), runs.
    let (verdict, seconds) = do_step(&fmu, "100");
    eprintln!("fmi2DoStep(0, 100): {verdict} in {seconds:.4} s");
    assert_eq!(verdict, "ok");
}

#[test]
fn a_non_finite_road_input_is_an_error_naming_the_input_not_a_lifted_wheel() {
    let dir = scratch("fmu_setnan");
    let fmu = export_fmu("quarter_car", &dir);
    let out = ok(fmu_check().arg("setnan").arg(&fmu));
    assert!(out.contains("refused h_road"), "{out}");
    assert!(
        out.contains("fmi2SetReal: input road height of channel `road` is not finite"),
        "{out}"
    );
}

/// CSV rows as numbers (header skipped).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// The road table `time, h…, hd…` the model sees in `vdyn simulate`: the scenario's ISO road
/// with the fade-in, every `TABLE_DT` up to `stop`.
fn road_table(
    model: &'static ModelAbi,
    c: &StudyConfig,
    key: &ScenarioKey,
    stop: f64,
    path: &Path,
) {
    let p = build_params(model, &[]).unwrap();
    let road = c.scenario(key).unwrap().road_input(&p).unwrap();
    let names: Vec<String> = vdyn_codegen::export::describe(
        &workspace().join(format!("model-spec/specs/{}.toml", model.name)),
    )
    .unwrap()
    .layout
    .roads
    .iter()
    .map(|r| r.ident.clone())
    .collect();
    let mut s = String::from("time");
    for prefix in ["h_", "hd_"] {
        for n in &names {
            s.push_str(&format!(",{prefix}{n}"));
        }
    }
    s.push('\n');
    let nr = model.n_road;
    let mut u = vec![0.0; 2 * nr];
    let steps = (stop / TABLE_DT).round() as usize;
    for i in 0..=steps {
        let t = i as f64 * TABLE_DT;
        road.fill(t, &mut u);
        let (r, rdot) = ramp(t, c.ramp_s);
        for k in 0..nr {
            u[nr + k] = r * u[nr + k] + rdot * u[k];
            u[k] *= r;
        }
        s.push_str(&format!("{t:?}"));
        for v in &u {
            s.push_str(&format!(",{v:?}"));
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

fn tire_outputs(model: &ModelAbi) -> Vec<String> {
    model
        .wheels
        .iter()
        .map(|w| model.outputs[w.force_output].to_string())
        .collect()
}

/// The largest difference of every tire force between the FMU (simulated by FMPy as `kind`)
/// and `vdyn simulate`, relative to the force's standard deviation, worst first.
fn agreement(sc: &Scenario, fmu: &Path, dir: &Path) -> Vec<(&'static str, f64)> {
    let model = &vdyn_kernels::tractor_semitrailer_air::ABI;
    let sim = dir.join(format!("{}_simulate.csv", sc.name));
    let num = |v: f64| format!("{v}");
    ok(vdyn()
        .args(["simulate", "--model", AIR_MODEL, "--road", ROAD, "--speed"])
        .arg(num(sc.speed_kmh))
        .args([
            "--length",
            &num(sc.length_m),
            "--transient",
            &num(TRANSIENT_S),
        ])
        .args(["--ramp", &num(RAMP_S), "--dt", &num(DT)])
        .args([
            "--band-min",
            &num(sc.band.0),
            "--band-max",
            &num(sc.band.1),
            "--out",
        ])
        .arg(&sim));
    let c = StudyConfig {
        models: vec![AIR_MODEL.into()],
        roads: vec![ROAD.into()],
        speeds_kmh: vec![sc.speed_kmh],
        length_m: sc.length_m,
        transient_s: TRANSIENT_S,
        ramp_s: RAMP_S,
        dt_s: DT,
        n_min: sc.band.0,
        n_max: sc.band.1,
        ..StudyConfig::default()
    };
    let key = ScenarioKey {
        model: AIR_MODEL.into(),
        road: ROAD.into(),
        speed_kmh: sc.speed_kmh,
        seed: 1,
        overrides: Vec::new(),
    };
    let stop = TRANSIENT_S + sc.length_m / (sc.speed_kmh / 3.6);
    let table = dir.join(format!("{}_road.csv", sc.name));
    road_table(model, &c, &key, stop + 0.01, &table);
    let tires = tire_outputs(model);
    let (header, reference) = read_csv(&sim);
    let mut worst_of = Vec::new();
    for &kind in sc.kinds {
        let out = dir.join(format!("{}_{kind}.csv", sc.name));
        ok(fmu_check()
            .args(["simulate"])
            .arg(fmu)
            .arg(kind)
            .arg(&table)
            .arg(&out)
            .args([num(stop), num(DT)])
            .args(&tires));
        let (fmu_header, fmu_rows) = read_csv(&out);
        let at = |t: f64| -> &Vec<f64> {
            let i = (t / DT).round() as usize;
            let row = &fmu_rows[i];
            assert!(
                (row[0] - t).abs() < 1e-9,
                "{kind}: row {i} is at {} not {t}",
                row[0]
            );
            row
        };
        // The FMU starts at the equilibrium with the road at zero: its first outputs are
        // the static ones `vdyn simulate` subtracts.
        let statics = at(0.0).clone();
        let mut worst: f64 = 0.0;
        for name in &tires {
            let fmu_col = fmu_header
                .iter()
                .position(|h| h == name)
                .unwrap_or_else(|| panic!("{kind}: no column {name}"));
            let col = header
                .iter()
                .position(|h| *h == format!("{name}_dev"))
                .unwrap_or_else(|| panic!("no column {name}_dev"));
            let dev: Vec<f64> = reference.iter().map(|r| r[col]).collect();
            let mean = dev.iter().sum::<f64>() / dev.len() as f64;
            let sd =
                (dev.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / dev.len() as f64).sqrt();
            let max_diff = reference
                .iter()
                .map(|r| (at(r[0])[fmu_col] - statics[fmu_col] - r[col]).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{} {kind} {name}: max |FMU - vdyn simulate| {max_diff:.3} N = {:.4} % of sd {sd:.1} N",
                sc.name,
                100.0 * max_diff / sd
            );
            worst = worst.max(max_diff / sd);
        }
        worst_of.push((kind, worst));
    }
    worst_of
}

#[test]
fn air_vehicle_fmu_agrees_with_vdyn_simulate() {
    let dir = scratch("fmu_simulate");
    let fmu = export_fmu(AIR_MODEL, &dir);
    for sc in [STUDY_ROAD, LONG_WAVE_ROAD] {
        for (kind, worst) in agreement(&sc, &fmu, &dir) {
            eprintln!(
                "{} {kind}: worst tire force {:.4} % of its sd",
                sc.name,
                100.0 * worst
            );
            assert!(
                worst < 1e-3,
                "{} {kind}: worst tire force {:.4} % of its sd",
                sc.name,
                100.0 * worst
            );
        }
    }
}

/// The quarter car with its spring rate solved for a ride height (`solve`): at the free
/// configuration the spring carries nothing, so the first Newton solve meets a singular
/// Jacobian and the statics retry from the coordinates' own equilibrium.
fn rate_for_ride_height(dir: &Path) -> PathBuf {
    let qc = workspace().join("model-spec/specs/quarter_car.toml");
    let text = std::fs::read_to_string(qc).unwrap().replace(
        "ks = { value = 313700.0, unit = \"N/m\", source = \"paper\",",
        "ks = { value = 313700.0, unit = \"N/m\", source = \"derived\", solve = \"sprung.z + 0.3\",",
    );
    assert!(text.contains("solve = \"sprung.z + 0.3\""));
    let spec = dir.join("ride_height.toml");
    std::fs::write(&spec, text).unwrap();
    spec
}

#[test]
fn a_rate_solved_for_a_ride_height_is_found_by_every_backend() {
    let dir = scratch("solve_rate");
    let spec = rate_for_ride_height(&dir);
    // The generator's check and the JIT: the model runs.
    let out = ok(vdyn()
        .args(["simulate", "--spec"])
        .arg(&spec)
        .args(["--road", "A", "--speed", "20", "--length", "100", "--out"])
        .arg(dir.join("run.csv")));
    assert!(out.contains("wrote"), "{out}");
    let gen = ok(vdyn().arg("check").arg(&spec));
    assert!(gen.contains("model `quarter_car`"), "{gen}");
    // C, through the FMU: initialization solves the statics in the generated C.
    let fmu = dir.join("ride_height.fmu");
    ok(vdyn()
        .args(["export", "--spec"])
        .arg(&spec)
        .args(["--lang", "fmu", "--out"])
        .arg(&fmu));
    let (verdict, _) = do_step(&fmu, "0.01");
    assert_eq!(verdict, "ok");
}
