//! What tests hook into the twin: faults planted for the test that the agreement checks catch a
//! wrong twin (tests/planted_faults.rs), as `Gpu::with_planted_faults` plants them in the
//! shaders, and a count of the curve searches' work. The twin is generic over its
//! [`TwinHooks`]: every run's twin has [`NoHooks`], whose answers are constants, so that its
//! build has no fault's branch and no counter; the tests' twins are other instances of the
//! same code (`TwinFaults`, and the work count of `CpuTwin::curve_searches`), which exist only
//! with the `test-hooks` feature (the workspace's tests turn it on; a library user's build has
//! none of them).

/// One deliberate error in the twin, at the place its name says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TwinFault {
    /// `evaluate`: the swing margin's sign flipped.
    SwingMarginSign,
    /// `status_word`: the ellipse's radii swapped.
    EllipseRadiiSwapped,
    /// `spherical_polygon_nearest`: each edge taken to the vertex after next.
    EdgeToVertexAfterNext,
    /// `status_word`: the singular flag dropped.
    SingularFlagDropped,
    /// `clamp_one`: the twist clamped to the farther bound.
    TwistFartherBound,
    /// `status_word`: twist-out reported as swing-out.
    TwistOutAsSwingOut,
    /// `polygon_contains`: an edge's crossing computed with a wrong coordinate.
    PolygonCrossingMisplaced,
    /// `twist_range_at`: the samples weighted by 1/angle instead of 1/angle².
    TwistWeightsLinear,
    /// `spherical_polygon_nearest`: an edge's foot accepted past the edge's end.
    FootPastArcEnd,
    /// `status_word`: the f32 error band ignored, so no row is handed to the reference.
    UncertainBandIgnored,
    /// `nearest_on_curve`: the ellipse's quarter reflected about the wrong axis.
    QuarterReflectedWrongly,
    /// `evaluate`: the twist range read at the nearest boundary point, not at the limb.
    TwistRangeAtNearest,
}

impl TwinFault {
    /// Every fault, in declaration order.
    pub const ALL: [TwinFault; 12] = [
        TwinFault::SwingMarginSign,
        TwinFault::EllipseRadiiSwapped,
        TwinFault::EdgeToVertexAfterNext,
        TwinFault::SingularFlagDropped,
        TwinFault::TwistFartherBound,
        TwinFault::TwistOutAsSwingOut,
        TwinFault::PolygonCrossingMisplaced,
        TwinFault::TwistWeightsLinear,
        TwinFault::FootPastArcEnd,
        TwinFault::UncertainBandIgnored,
        TwinFault::QuarterReflectedWrongly,
        TwinFault::TwistRangeAtNearest,
    ];

    /// The fault of this name (its variant's, as `SwingMarginSign`).
    pub fn named(name: &str) -> Option<TwinFault> {
        TwinFault::ALL.into_iter().find(|f| format!("{f:?}") == name)
    }
}

// ALL holds every variant: its length is the last one's number plus one.
const _: () = assert!(TwinFault::ALL.len() == TwinFault::TwistRangeAtNearest as usize + 1);

/// A set of planted faults, for the planted-fault tests.
#[cfg(feature = "test-hooks")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TwinFaults(u32);

#[cfg(feature = "test-hooks")]
impl TwinFaults {
    /// The set of `faults`.
    pub fn of(faults: &[TwinFault]) -> TwinFaults {
        TwinFaults(faults.iter().fold(0, |bits, &f| bits | 1 << f as u32))
    }

    /// Whether `fault` is planted.
    #[inline]
    pub fn has(self, fault: TwinFault) -> bool {
        self.0 & 1 << fault as u32 != 0
    }

    /// Whether none is.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

/// What a twin is built with: the faults planted in it, and whether it counts its searches'
/// work. Each implementation is its own instance of the twin's code.
pub trait TwinHooks: Copy + Send + Sync {
    /// Whether `fault` is planted.
    fn planted(self, fault: TwinFault) -> bool;
    /// Whether any is.
    fn plants_any(self) -> bool;
    /// Whether the curve searches count the frames and samples they evaluate.
    const COUNTS_WORK: bool;
}

/// Every run's twin: no fault, no count (constants, so the compiler removes both).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoHooks;

impl TwinHooks for NoHooks {
    #[inline(always)]
    fn planted(self, _: TwinFault) -> bool {
        false
    }
    #[inline(always)]
    fn plants_any(self) -> bool {
        false
    }
    const COUNTS_WORK: bool = false;
}

#[cfg(feature = "test-hooks")]
impl TwinHooks for TwinFaults {
    #[inline]
    fn planted(self, fault: TwinFault) -> bool {
        self.has(fault)
    }
    fn plants_any(self) -> bool {
        !self.is_empty()
    }
    const COUNTS_WORK: bool = false;
}

/// The twin of `CpuTwin::curve_searches`: no fault, its searches' work counted.
#[cfg(feature = "test-hooks")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CountsWork;

#[cfg(feature = "test-hooks")]
impl TwinHooks for CountsWork {
    fn planted(self, _: TwinFault) -> bool {
        false
    }
    fn plants_any(self) -> bool {
        false
    }
    const COUNTS_WORK: bool = true;
}
