//! One model's JIT module: every function of the kernel ABI defined in Cranelift, compiled,
//! and the [`ModelAbi`] table around their addresses.

use cranelift_codegen::ir::{
    types, AbiParam, InstBuilder, MemFlagsData, Signature, UserFuncName, Value,
};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_codegen::Context;
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{default_libcall_names, FuncId, Linkage, Module};
use vdyn_codegen::backend::infix::copies_rates;
use vdyn_codegen::kernel::identity::content_hash;
use vdyn_codegen::kernel::{Block, FnKind, KernelDesc, Reads};
use vdyn_model::abi::{LaneFn, LaneFns, ScalarFn, ScalarFns};
use vdyn_model::{Isa, ModelAbi, ParamInfo, RoadChannel, Wheel};

use crate::emit::{Emitter, Flavor, Frame, Imports, Sizes, Unsupported, V};
use crate::params::{BlockFn, Bound, Level, Programs};
use crate::shims::{self, Math};

/// Why a spec could not be compiled.
#[derive(Debug, thiserror::Error)]
pub enum JitError {
    /// The spec has errors (the located report, as at build time).
    #[error("{0}")]
    Spec(String),
    /// Cranelift refused a function (a bug: every valid description compiles).
    #[error("cannot compile model `{model}` to machine code: {why}")]
    Codegen {
        /// Model name.
        model: String,
        /// What failed.
        why: String,
    },
    /// This CPU is not one Cranelift compiles for.
    #[error("the JIT does not support this machine: {0}")]
    Host(String),
}

/// A string that lives as long as the program (a compiled model never goes away).
fn leak(s: &str) -> &'static str {
    Box::leak(s.to_owned().into_boxed_str())
}

fn leak_slice<T>(v: Vec<T>) -> &'static [T] {
    Box::leak(v.into_boxed_slice())
}

/// The pointer type's Cranelift type.
const PTR: types::Type = types::I64;

/// A function's arguments.
#[derive(Clone, Copy, Debug)]
enum Args {
    /// `(t: f64, x, u, v, dx, y)`: the scalar entry points.
    Scalar,
    /// `(t: *const f64, x, u, v, dx, y)`: the lane entry points.
    Lanes,
    /// `(x, u, v) -> f64`: the energy.
    Energy,
    /// `(q, v, out)`: mass matrix and the parameter programs.
    Static,
    /// `(v, out)`: road offsets.
    Values,
}

/// Where a function's results go.
#[derive(Clone, Debug)]
enum Sink {
    /// The accelerations, into `dx` after the copied rates.
    Derivatives,
    /// The accelerations into `dx`, then the outputs into `y`.
    Fused,
    /// The outputs into `y`.
    Outputs,
    /// `out`, in order.
    Out,
    /// The values, at these indices (derived parameters, the cache).
    Values(Vec<usize>),
    /// The return value.
    Return,
}

/// One block of a function: what it computes, what it reads, where its results go.
type Part<'d> = (&'d Block, Reads, Sink);

struct Jit<'d> {
    module: JITModule,
    ctx: Context,
    fctx: FunctionBuilderContext,
    desc: &'d KernelDesc,
    sizes: Sizes,
    shim_ids: Vec<(&'static str, FuncId)>,
    next: u32,
}

impl<'d> Jit<'d> {
    fn new(desc: &'d KernelDesc) -> Result<Self, JitError> {
        let mut flags = settings::builder();
        let set = |f: &mut settings::Builder, k: &str, v: &str| {
            f.set(k, v).map_err(|e| JitError::Host(e.to_string()))
        };
        set(&mut flags, "opt_level", "speed")?;
        set(&mut flags, "use_colocated_libcalls", "false")?;
        set(&mut flags, "is_pic", "false")?;
        let isa = cranelift_native::builder()
            .map_err(|e| JitError::Host(e.to_string()))?
            .finish(settings::Flags::new(flags))
            .map_err(|e| JitError::Host(e.to_string()))?;
        let mut builder = JITBuilder::with_isa(isa, default_libcall_names());
        let all = shims::all();
        for s in &all {
            builder.symbol(s.symbol, s.address);
        }
        let mut module = JITModule::new(builder);
        let mut shim_ids = Vec::new();
        for s in &all {
            let mut sig = module.make_signature();
            for _ in 0..s.arity {
                sig.params.push(AbiParam::new(types::F64));
            }
            sig.returns.push(AbiParam::new(types::F64));
            let id = module
                .declare_function(s.symbol, Linkage::Import, &sig)
                .map_err(|e| JitError::Host(e.to_string()))?;
            shim_ids.push((s.symbol, id));
        }
        Ok(Jit {
            ctx: module.make_context(),
            module,
            fctx: FunctionBuilderContext::new(),
            desc,
            sizes: Sizes::of(&desc.layout),
            shim_ids,
            next: 0,
        })
    }

    fn fail(&self, why: impl ToString) -> JitError {
        JitError::Codegen {
            model: self.desc.layout.name.clone(),
            why: why.to_string(),
        }
    }

    fn signature(&self, args: Args) -> Signature {
        let mut sig = self.module.make_signature();
        let p = |sig: &mut Signature, t| sig.params.push(AbiParam::new(t));
        match args {
            Args::Scalar | Args::Lanes => {
                p(
                    &mut sig,
                    if matches!(args, Args::Scalar) {
                        types::F64
                    } else {
                        PTR
                    },
                );
                for _ in 0..5 {
                    p(&mut sig, PTR);
                }
            }
            Args::Energy => {
                for _ in 0..3 {
                    p(&mut sig, PTR);
                }
                sig.returns.push(AbiParam::new(types::F64));
            }
            Args::Static => {
                for _ in 0..3 {
                    p(&mut sig, PTR);
                }
            }
            Args::Values => {
                for _ in 0..2 {
                    p(&mut sig, PTR);
                }
            }
        }
        sig
    }

    /// Define one function computing `parts` in order. Its buffers hold `lanes` doubles
    /// per component, computed `flavor.width` at a time (one pass per group, the pointers
    /// advanced by the group's bytes). `rates`: first copy the rates into `dx`.
    fn define(
        &mut self,
        args: Args,
        flavor: Flavor,
        lanes: usize,
        parts: &[Part<'_>],
        rates: bool,
    ) -> Result<FuncId, JitError> {
        let sig = self.signature(args);
        self.next += 1;
        let name = format!("f{}", self.next);
        let id = self
            .module
            .declare_function(&name, Linkage::Local, &sig)
            .map_err(|e| self.fail(e))?;
        self.ctx.func.signature = sig;
        self.ctx.func.name = UserFuncName::user(0, id.as_u32());
        let mut imports = Imports::default();
        let sizes = self.sizes;
        let config = self.module.target_config();
        let mut b = FunctionBuilder::new(&mut self.ctx.func, &mut self.fctx);
        for (symbol, fid) in &self.shim_ids {
            let r = self.module.declare_func_in_func(*fid, b.func);
            imports.insert(symbol, r);
        }
        let entry = b.create_block();
        b.append_block_params_for_function_params(entry);
        b.switch_to_block(entry);
        let ps: Vec<Value> = b.block_params(entry).to_vec();
        let stride = i32::try_from(8 * lanes).unwrap_or(8);
        let width = usize::from(flavor.width);
        let mut status = Ok(());
        let mut returned = None;
        for pass in 0..lanes / width {
            let shift = i64::try_from(8 * width * pass).unwrap_or(0);
            let mut adv = |p: Value| {
                if shift == 0 {
                    p
                } else {
                    b.ins().iadd_imm_s(p, shift)
                }
            };
            let ptrs = match args {
                Args::Scalar => Ptrs {
                    t: Some(Time::Value(ps[0])),
                    x: Some(ps[1]),
                    u: Some(ps[2]),
                    v: ps[3],
                    dx: Some(ps[4]),
                    y: Some(ps[5]),
                    out: None,
                },
                Args::Lanes => Ptrs {
                    t: Some(Time::At(adv(ps[0]))),
                    x: Some(adv(ps[1])),
                    u: Some(adv(ps[2])),
                    v: adv(ps[3]),
                    dx: Some(adv(ps[4])),
                    y: Some(adv(ps[5])),
                    out: None,
                },
                Args::Energy => Ptrs {
                    t: None,
                    x: Some(ps[0]),
                    u: Some(ps[1]),
                    v: ps[2],
                    dx: None,
                    y: None,
                    out: None,
                },
                Args::Static => Ptrs {
                    t: None,
                    x: Some(ps[0]),
                    u: None,
                    v: ps[1],
                    dx: None,
                    y: None,
                    out: Some(ps[2]),
                },
                Args::Values => Ptrs {
                    t: None,
                    x: None,
                    u: None,
                    v: ps[0],
                    dx: None,
                    y: None,
                    out: Some(ps[1]),
                },
            };
            let t: Option<V> = match ptrs.t {
                Some(Time::Value(t)) => Some(t),
                Some(Time::At(p)) => Some(b.ins().load(flavor.ty(), MemFlagsData::trusted(), p, 0)),
                None => None,
            };
            for (block, reads, sink) in parts {
                let frame = Frame {
                    t,
                    x: ptrs.x,
                    u: ptrs.u,
                    v: ptrs.v,
                    reads: *reads,
                    stride,
                };
                let e = Emitter::new(&mut b, frame, flavor, sizes, &imports);
                if rates {
                    if let (Some(x), Some(dx)) = (ptrs.x, ptrs.dx) {
                        for k in 0..sizes.n_coord {
                            let r = e.load(x, sizes.n_coord + k);
                            e.store(dx, k, r);
                        }
                    }
                }
                match e.block(block) {
                    Ok(values) => {
                        if let Err(why) = ptrs.sink(&e, sink, values, sizes.n_coord, &mut returned)
                        {
                            status = Err(Unsupported(why));
                        }
                    }
                    Err(err) => status = Err(err),
                }
                if status.is_err() {
                    break;
                }
            }
        }
        if matches!(args, Args::Energy) {
            let r = match returned {
                Some(r) => r,
                None => b.ins().f64const(f64::NAN),
            };
            b.ins().return_(&[r]);
        } else {
            b.ins().return_(&[]);
        }
        b.seal_all_blocks();
        b.finalize(config);
        status.map_err(|Unsupported(why)| self.fail(why))?;
        self.module
            .define_function(id, &mut self.ctx)
            .map_err(|e| self.fail(format!("{e:?}")))?;
        self.module.clear_context(&mut self.ctx);
        Ok(id)
    }
}

/// Where a function's time comes from.
#[derive(Clone, Copy, Debug)]
enum Time {
    /// An argument (scalar).
    Value(Value),
    /// A buffer of lanes.
    At(Value),
}

/// A function's argument pointers (for one pass over its lanes).
#[derive(Clone, Copy, Debug)]
struct Ptrs {
    t: Option<Time>,
    x: Option<Value>,
    u: Option<Value>,
    v: Value,
    dx: Option<Value>,
    y: Option<Value>,
    out: Option<Value>,
}

impl Ptrs {
    /// Write a block's `values` where `sink` says.
    fn sink(
        &self,
        e: &Emitter<'_, '_>,
        sink: &Sink,
        values: Vec<V>,
        n: usize,
        returned: &mut Option<V>,
    ) -> Result<(), String> {
        let need = |p: Option<Value>, what: &str| p.ok_or_else(|| format!("no {what} argument"));
        for (k, val) in values.into_iter().enumerate() {
            match sink {
                Sink::Derivatives => e.store(need(self.dx, "dx")?, n + k, val),
                Sink::Fused if k < n => e.store(need(self.dx, "dx")?, n + k, val),
                Sink::Fused => e.store(need(self.y, "y")?, k - n, val),
                Sink::Outputs => e.store(need(self.y, "y")?, k, val),
                Sink::Out => e.store(need(self.out, "out")?, k, val),
                Sink::Values(at) => match at.get(k) {
                    Some(&i) => e.store(self.v, i, val),
                    None => return Err(format!("result {k} has no value slot")),
                },
                Sink::Return => *returned = Some(val),
            }
        }
        Ok(())
    }
}

/// The ids of one set of kernel entry points.
struct KernelIds {
    derivatives: FuncId,
    outputs: FuncId,
    both: FuncId,
}

fn kernels(
    jit: &mut Jit<'_>,
    args: Args,
    flavor: Flavor,
    lanes: usize,
) -> Result<KernelIds, JitError> {
    let desc = jit.desc;
    let part = |kind: FnKind, sink| (&desc.function(kind).block, kind.reads(), sink);
    let d = [part(FnKind::Derivatives, Sink::Derivatives)];
    let derivatives = jit.define(args, flavor, lanes, &d, copies_rates(FnKind::Derivatives))?;
    let f = [part(FnKind::DerivativesOutputs, Sink::Fused)];
    let both = jit.define(
        args,
        flavor,
        lanes,
        &f,
        copies_rates(FnKind::DerivativesOutputs),
    )?;
    let o = [part(FnKind::Outputs, Sink::Outputs)];
    let outputs = jit.define(args, flavor, lanes, &o, false)?;
    Ok(KernelIds {
        derivatives,
        outputs,
        both,
    })
}

/// Compile `desc` into a kernel ABI table.
pub(crate) fn compile(desc: &KernelDesc) -> Result<&'static ModelAbi, JitError> {
    let lay = &desc.layout;
    let mut jit = Jit::new(desc)?;
    let sizes = jit.sizes;
    let scalar = kernels(&mut jit, Args::Scalar, Flavor::SCALAR, 1)?;
    let lane = Flavor {
        width: 1,
        fused: true,
        math: Math::Lanes,
    };
    let single = kernels(&mut jit, Args::Lanes, lane, 1)?;
    let avx2 = if Isa::Avx2.available() {
        // Four lanes as two passes of f64x2, one after the other.
        let pair = Flavor { width: 2, ..lane };
        Some(kernels(&mut jit, Args::Lanes, pair, 4)?)
    } else {
        None
    };
    let out = |kind: FnKind| (&desc.function(kind).block, kind.reads(), Sink::Out);
    let mass = [out(FnKind::MassMatrix)];
    let mass = jit.define(Args::Static, Flavor::SCALAR, 1, &mass, false)?;
    let gaps = [out(FnKind::StopGaps)];
    let gaps = jit.define(Args::Static, Flavor::SCALAR, 1, &gaps, false)?;
    let energy = [(
        &desc.function(FnKind::Energy).block,
        Reads::Dynamic,
        Sink::Return,
    )];
    let energy = jit.define(Args::Energy, Flavor::SCALAR, 1, &energy, false)?;
    let offsets = [out(FnKind::RoadOffsets)];
    let offsets = jit.define(Args::Values, Flavor::SCALAR, 1, &offsets, false)?;
    // The parameter programs.
    let derived: Vec<_> = desc
        .params
        .derived
        .iter()
        .map(|(i, b)| (b, Reads::Params, Sink::Values(vec![*i])))
        .collect();
    let derive = jit.define(Args::Static, Flavor::SCALAR, 1, &derived, false)?;
    let bounds = [(&desc.params.bounds, Reads::Params, Sink::Out)];
    let bounds = jit.define(Args::Static, Flavor::SCALAR, 1, &bounds, false)?;
    let cache_slots = (0..lay.cache.len()).map(|k| sizes.cache(k)).collect();
    let cache = [(&desc.params.cache, Reads::Params, Sink::Values(cache_slots))];
    let cache = jit.define(Args::Static, Flavor::SCALAR, 1, &cache, false)?;
    let residual = [out(FnKind::StaticResidual)];
    let residual = jit.define(Args::Static, Flavor::SCALAR, 1, &residual, false)?;
    let jacobian = [out(FnKind::StaticJacobian)];
    let jacobian = jit.define(Args::Static, Flavor::SCALAR, 1, &jacobian, false)?;
    let contact = [out(FnKind::Contact)];
    let contact = jit.define(Args::Static, Flavor::SCALAR, 1, &contact, false)?;
    let ride = [out(FnKind::RideDeflections)];
    let ride = jit.define(Args::Static, Flavor::SCALAR, 1, &ride, false)?;
    jit.module.finalize_definitions().map_err(|e| jit.fail(e))?;
    let m = &jit.module;
    let addr = |id: FuncId| m.get_finalized_function(id);
    // SAFETY (every transmute below): each function was defined with the signature of the
    // pointer type it becomes (`Jit::signature`), in the platform's C calling convention,
    // and its code lives as long as the program (the module is leaked below).
    let scalar_fn = |id: FuncId| unsafe { std::mem::transmute::<*const u8, ScalarFn>(addr(id)) };
    let lane_fn = |id: FuncId| unsafe { std::mem::transmute::<*const u8, LaneFn>(addr(id)) };
    let block_fn = |id: FuncId| unsafe { std::mem::transmute::<*const u8, BlockFn>(addr(id)) };
    let scalar_fns = ScalarFns {
        derivatives: scalar_fn(scalar.derivatives),
        outputs: scalar_fn(scalar.outputs),
        derivatives_outputs: scalar_fn(scalar.both),
        // SAFETY: as above.
        mass_matrix: unsafe { std::mem::transmute::<*const u8, MassFn>(addr(mass)) },
        // SAFETY: as above.
        energy: unsafe { std::mem::transmute::<*const u8, EnergyFn>(addr(energy)) },
        // SAFETY: as above.
        road_offsets: unsafe { std::mem::transmute::<*const u8, OffsetsFn>(addr(offsets)) },
        // SAFETY: as above (the mass matrix's signature: state, values, out).
        stop_gaps: unsafe { std::mem::transmute::<*const u8, MassFn>(addr(gaps)) },
    };
    let lane_fns = |ids: &KernelIds, lanes| LaneFns {
        lanes,
        derivatives: lane_fn(ids.derivatives),
        derivatives_outputs: lane_fn(ids.both),
    };
    let n_values = sizes.cache(lay.cache.len());
    let mut initial = vec![0.0; n_values];
    for (i, p) in lay.params.iter().enumerate() {
        initial[i] = p.default.unwrap_or(f64::NAN);
    }
    let programs = Programs {
        n_coord: lay.n_coord(),
        n_state: lay.n_state(),
        n_values,
        ride_at: sizes.ride(0),
        n_ride: lay.ride.len(),
        initial,
        bounds: lay
            .bounds
            .iter()
            .map(|b| Bound {
                message: leak(&b.message),
                rule: b.rule,
            })
            .collect(),
        levels: lay
            .levels
            .iter()
            .map(|l| Level {
                param: l.param,
                start: l.start,
                scale: l.scale,
                range: l.range.as_ref().map(|(r, m)| (*r, leak(m))),
            })
            .collect(),
        wheel_messages: lay
            .wheels
            .iter()
            .map(|w| {
                leak(&format!(
                    "wheel `{}` does not press on the road at static equilibrium",
                    w.name
                ))
            })
            .collect(),
        derive: block_fn(derive),
        bound_values: block_fn(bounds),
        cache: block_fn(cache),
        residual: block_fn(residual),
        jacobian: block_fn(jacobian),
        contact: block_fn(contact),
        ride: block_fn(ride),
    };
    let abi = ModelAbi {
        name: leak(&lay.name),
        doc: leak(&lay.doc),
        content_hash: leak(&content_hash(desc)),
        ops: desc.stats.derivatives_kernel_ops,
        n_coord: lay.n_coord(),
        n_state: lay.n_state(),
        n_road: lay.n_road(),
        n_output: lay.outputs.len(),
        n_values,
        coordinates: leak_slice(lay.coords.iter().map(|c| leak(&c.name)).collect()),
        coordinate_units: leak_slice(lay.coords.iter().map(|c| c.unit).collect()),
        outputs: leak_slice(lay.outputs.iter().map(|o| leak(&o.name)).collect()),
        roads: leak_slice(
            lay.roads
                .iter()
                .map(|r| RoadChannel {
                    name: leak(&r.name),
                    track: r.track,
                })
                .collect(),
        ),
        wheels: leak_slice(
            lay.wheels
                .iter()
                .map(|w| Wheel {
                    name: leak(&w.name),
                    axle: leak(&w.axle),
                    road: w.road,
                    force_output: w.force_output,
                })
                .collect(),
        ),
        axles: leak_slice(lay.axles.iter().map(|a| leak(a)).collect()),
        stops: leak_slice(lay.ride.iter().map(|r| leak(&r.element)).collect()),
        params: leak_slice(
            lay.params
                .iter()
                .map(|p| ParamInfo {
                    name: leak(&p.name),
                    unit: leak(&p.unit),
                    provenance: p.provenance,
                    note: leak(&p.note),
                    derived: !p.settable(),
                    range: p.range,
                })
                .collect(),
        ),
        programs: Box::leak(Box::new(programs)),
        scalar: scalar_fns,
        single: lane_fns(&single, 1),
        avx2: avx2.as_ref().map(|ids| lane_fns(ids, 4)),
        avx512: None,
    };
    // The code stays mapped for the program's life.
    Box::leak(Box::new(jit.module));
    Ok(Box::leak(Box::new(abi)))
}

type MassFn = unsafe extern "C" fn(x: *const f64, v: *const f64, out: *mut f64);
type EnergyFn = unsafe extern "C" fn(x: *const f64, u: *const f64, v: *const f64) -> f64;
type OffsetsFn = unsafe extern "C" fn(v: *const f64, out: *mut f64);
