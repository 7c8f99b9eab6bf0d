//! Run-time choice of the lane type: the widest instruction set the CPU has.
//!
//! Code that runs in lanes implements [`LaneTask`]: one method generic over the lane type.
//! [`run`] calls it with 8 lanes of AVX-512F, 4 lanes of AVX2 or one lane of the portable
//! [`Lanes`] reference, inside a `#[target_feature]` function so that the whole task is
//! compiled for that instruction set. Every choice gives the same bits in every lane.
//!
//! The x86 lane types are private to this crate: they exist only inside the dispatched
//! functions, after the CPU was checked. The kernel ABI's lane entry points
//! ([`crate::abi::LaneFns`]) are the other place they are used, behind `unsafe` functions
//! whose callers check the instruction set first.
//!
//! Without the `std` feature the CPU cannot be asked: only [`Isa::Single`] is available.

#[cfg(target_arch = "x86_64")]
pub(crate) mod x86;

use crate::{Lanes, Real};

/// The instruction set lanes run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// 8 lanes, AVX-512F.
    Avx512,
    /// 4 lanes, AVX2 and FMA.
    Avx2,
    /// 1 lane of portable code (no SIMD instructions required): the reference every lane
    /// type equals, and the fallback on CPUs without AVX2.
    Single,
}

impl Isa {
    /// Every instruction set, widest first.
    pub const ALL: [Isa; 3] = [Isa::Avx512, Isa::Avx2, Isa::Single];

    /// The widest instruction set this CPU runs.
    pub fn best() -> Isa {
        Isa::ALL
            .into_iter()
            .find(|i| i.available())
            .unwrap_or(Isa::Single)
    }

    /// True when this CPU runs it.
    pub fn available(self) -> bool {
        match self {
            #[cfg(all(target_arch = "x86_64", feature = "std"))]
            Isa::Avx512 => std::is_x86_feature_detected!("avx512f"),
            #[cfg(all(target_arch = "x86_64", feature = "std"))]
            Isa::Avx2 => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(not(all(target_arch = "x86_64", feature = "std")))]
            Isa::Avx512 | Isa::Avx2 => false,
            Isa::Single => true,
        }
    }

    /// Lanes per vector.
    pub fn lanes(self) -> usize {
        match self {
            Isa::Avx512 => 8,
            Isa::Avx2 => 4,
            Isa::Single => 1,
        }
    }

    /// Its name: `avx512`, `avx2`, `single`.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Single => "single",
        }
    }

    /// The instruction set of a name.
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.name() == name)
    }
}

/// Work that runs in lanes of any [`Real`] type.
pub trait LaneTask {
    /// What it returns.
    type Output;
    /// Do the work with lane type `R` (`R::LANES` lanes). Mark implementations
    /// `#[inline(always)]`: their body is compiled for the chosen instruction set only when
    /// it is inlined into the dispatching function.
    fn run<R: Real>(self) -> Self::Output;
}

/// Run `task` with the lane type of `isa`, or of the widest available one when `isa` is not
/// available on this CPU.
pub fn run<T: LaneTask>(isa: Isa, task: T) -> T::Output {
    let isa = if isa.available() { isa } else { Isa::best() };
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU supports AVX-512F (checked above).
        Isa::Avx512 => unsafe { run_avx512(task) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU supports AVX2 and FMA (checked above).
        Isa::Avx2 => unsafe { run_avx2(task) },
        _ => task.run::<Lanes<1>>(),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn run_avx512<T: LaneTask>(task: T) -> T::Output {
    task.run::<x86::F64x8>()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2<T: LaneTask>(task: T) -> T::Output {
    task.run::<x86::F64x4>()
}
