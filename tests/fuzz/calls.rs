//! One fuzz case: a sequence of FMI 2.0 calls, described independently of any model (indices are
//! taken modulo the model's variable lists when the call runs), with its proptest strategy.

use proptest::prelude::*;
use serde::{Deserialize, Serialize};

/// Which component a call goes to.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Target {
    /// The live instance in slot 0 or 1 (the call is skipped if the slot is empty).
    Slot(u8),
    /// A pointer this case freed earlier (the k-th, modulo their number; skipped if none).
    Freed(u8),
    /// The address of memory the test owns, never an instance.
    Foreign,
    Null,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Guid {
    Valid,
    /// The valid GUID with one character changed.
    Altered(u8),
    Empty,
    Garbage,
    Null,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Uri {
    /// `file:///…/resources` of the unzipped FMU.
    Valid,
    /// `file://localhost/…/resources`.
    Localhost,
    /// `file:/…/resources`.
    SingleSlash,
    /// A folder that does not exist.
    Missing,
    Relative,
    Http,
    BadEscape,
    Empty,
    Null,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct InstantiateArgs {
    pub slot: u8,
    pub name: Option<String>,
    pub guid: Guid,
    pub uri: Uri,
    pub fmu_type: i32,
    pub logging_on: bool,
    pub null_logger: bool,
    pub null_functions: bool,
}

/// A value reference of the call's type.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Vr {
    /// The k-th variable of that type that the standard lets the call set in the current state
    /// (modulo their number; for a getter or if there is none: as Var).
    Settable(u16),
    /// The k-th variable of that type (modulo their number).
    Var(u16),
    /// The value reference of the k-th variable of any type (may not be of this type).
    Any(u16),
    Raw(u32),
}

/// A number to set, resolved against the variable it goes to.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Num {
    Start,
    Min,
    Max,
    /// start + x · (1 + |start|), x in [-1, 1].
    Near(f64),
    /// Near, clamped to the variable's range.
    NearIn(f64),
    /// min + u (max - min) for a bounded variable, u in [0, 1] (else Near).
    Within(f64),
    Raw(f64),
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Text {
    Start,
    /// One of the names the models know (robots, rigs, files, bodies).
    Known(u8),
    Bytes(Vec<u8>),
    Null,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Time {
    Current,
    Off(f64),
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Step {
    /// k nominal steps (the DefaultExperiment's stepSize).
    Nominal(u8),
    Raw(f64),
}

/// Which FMU-state object a call passes.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum StateRef {
    /// The k-th object handed out and not freed (modulo; NULL if none).
    Live(u8),
    /// One freed earlier (skipped if none).
    Freed(u8),
    /// A live state of another model's instance.
    OtherModel,
    /// Memory the test owns.
    Foreign,
    Null,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Bytes {
    /// The k-th serialized state of this case, unchanged.
    Saved(u8),
    Truncated(u8, u16),
    /// Bit `b` (modulo the length in bits) flipped.
    Flipped(u8, u32),
    /// A serialized state of another model.
    OtherModel,
    Random(Vec<u8>),
    Empty,
    /// NULL with a non-zero size.
    Null,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Call {
    Instantiate(InstantiateArgs),
    FreeInstance(Target),
    SetDebugLogging(Target, bool, Vec<Option<u8>>),
    SetupExperiment(Target, Option<f64>, f64, Option<f64>),
    EnterInit(Target),
    ExitInit(Target),
    Terminate(Target),
    Reset(Target),
    GetReal(Target, Vec<Vr>, bool),
    GetInteger(Target, Vec<Vr>, bool),
    GetBoolean(Target, Vec<Vr>, bool),
    GetString(Target, Vec<Vr>, bool),
    SetReal(Target, Vec<(Vr, Num)>, bool),
    SetInteger(Target, Vec<(Vr, Num)>, bool),
    SetBoolean(Target, Vec<(Vr, i32)>, bool),
    SetString(Target, Vec<(Vr, Text)>, bool),
    DoStep(Target, Time, Step, bool),
    CancelStep(Target),
    /// fmi2Get{,Real,Integer,Boolean,String}Status (0-4), the status kind, a NULL value pointer.
    GetStatus(Target, u8, i32, bool),
    GetFmuState(Target, StateRef),
    SetFmuState(Target, StateRef),
    FreeFmuState(Target, StateRef),
    SerializedSize(Target, StateRef),
    /// Serialize into a buffer of (size + delta) bytes.
    Serialize(Target, StateRef, i8),
    DeSerialize(Target, Bytes, StateRef),
    /// The unsupported derivatives functions (0-2).
    Derivatives(Target, u8),
    /// A Model-Exchange function (0-9).
    ModelExchange(Target, u8),
}

/// One case: the model under test (index into the list of FMUs), another model for foreign
/// states, and the calls after slot 0 has been instantiated.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Case {
    pub model: usize,
    /// Slot 0 before the calls: 0 instantiated, 1 in initialization mode, 2 in step mode.
    pub start: u8,
    pub other: usize,
    pub calls: Vec<Call>,
}

/// `prop_oneof!` whose zero-weight options are left out (proptest refuses a weight of 0).
macro_rules! weighted {
    ($($w:expr => $s:expr),+ $(,)?) => {
        proptest::strategy::Union::new_weighted(
            vec![$(($w, $s.boxed())),+].into_iter().filter(|(w, _)| *w > 0).collect(),
        )
    };
}

fn target() -> impl Strategy<Value = Target> {
    prop_oneof![
        60 => Just(Target::Slot(0)),
        6 => Just(Target::Slot(1)),
        1 => any::<u8>().prop_map(Target::Freed),
        1 => Just(Target::Foreign),
        1 => Just(Target::Null),
    ]
}

/// IEEE special and extreme values (NaN, ±inf, the largest, denormals, signed zero).
fn special_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(-f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(1e300),
        Just(-1e300),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(-5e-324),
        Just(0.0),
        Just(-0.0),
        Just(1e10),
        any::<f64>(),
    ]
}

/// `deep`: mostly values near the start value, so that the model keeps stepping.
fn num(deep: bool) -> impl Strategy<Value = Num> {
    let near = if deep { -0.01..0.01f64 } else { -1.0..1.0f64 };
    let (w_edge, w_raw) = if deep { (0, 0) } else { (1, 2) };
    weighted![
        6 => Just(Num::Start),
        w_edge => Just(Num::Min),
        w_edge => Just(Num::Max),
        8 => near.prop_map(if deep { Num::NearIn } else { Num::Near }),
        3 * w_edge => (0.0..=1.0f64).prop_map(Num::Within),
        w_raw => special_f64().prop_map(Num::Raw),
    ]
}

fn vr(deep: bool) -> impl Strategy<Value = Vr> {
    let (settable, other) = if deep { (60, 1) } else { (16, 4) };
    prop_oneof![
        settable => any::<u16>().prop_map(Vr::Settable),
        other => any::<u16>().prop_map(Vr::Var),
        1 => any::<u16>().prop_map(Vr::Any),
        1 => prop_oneof![Just(u32::MAX), Just(1_000_000), any::<u32>()].prop_map(Vr::Raw),
    ]
}

fn vrs(deep: bool) -> impl Strategy<Value = Vec<Vr>> {
    proptest::collection::vec(vr(deep), 0..if deep { 4 } else { 8 })
}

fn text() -> impl Strategy<Value = Text> {
    prop_oneof![
        3 => Just(Text::Start),
        3 => any::<u8>().prop_map(Text::Known),
        1 => proptest::collection::vec(1..=255u8, 0..40).prop_map(Text::Bytes),
        1 => Just(Text::Null),
    ]
}

fn state_ref(deep: bool) -> impl Strategy<Value = StateRef> {
    let odd = if deep { 0 } else { 1 };
    weighted![
        8 => any::<u8>().prop_map(StateRef::Live),
        2 * odd => any::<u8>().prop_map(StateRef::Freed),
        odd => Just(StateRef::OtherModel),
        odd => Just(StateRef::Foreign),
        2 => Just(StateRef::Null),
    ]
}

fn bytes(deep: bool) -> impl Strategy<Value = Bytes> {
    let bad = if deep { 0 } else { 1 };
    weighted![
        6 => any::<u8>().prop_map(Bytes::Saved),
        2 * bad => (any::<u8>(), any::<u16>()).prop_map(|(k, n)| Bytes::Truncated(k, n)),
        3 * bad => (any::<u8>(), any::<u32>()).prop_map(|(k, b)| Bytes::Flipped(k, b)),
        bad => Just(Bytes::OtherModel),
        bad => proptest::collection::vec(any::<u8>(), 0..64).prop_map(Bytes::Random),
        bad => Just(Bytes::Empty),
        bad => Just(Bytes::Null),
    ]
}

fn instantiate() -> impl Strategy<Value = InstantiateArgs> {
    let guid = prop_oneof![
        8 => Just(Guid::Valid),
        1 => any::<u8>().prop_map(Guid::Altered),
        1 => Just(Guid::Empty),
        1 => Just(Guid::Garbage),
        1 => Just(Guid::Null),
    ];
    let uri = prop_oneof![
        8 => Just(Uri::Valid),
        1 => Just(Uri::Localhost),
        1 => Just(Uri::SingleSlash),
        1 => Just(Uri::Missing),
        1 => Just(Uri::Relative),
        1 => Just(Uri::Http),
        1 => Just(Uri::BadEscape),
        1 => Just(Uri::Empty),
        1 => Just(Uri::Null),
    ];
    let name = prop_oneof![8 => Just(Some("fuzz".to_string())), 1 => Just(Some(String::new())), 1 => Just(None)];
    let fmu_type = prop_oneof![8 => Just(1), 1 => Just(0), 1 => any::<i32>()];
    (0..2u8, name, guid, uri, fmu_type, any::<bool>(), proptest::bool::weighted(0.05), proptest::bool::weighted(0.05))
        .prop_map(|(slot, name, guid, uri, fmu_type, logging_on, null_logger, null_functions)| InstantiateArgs {
            slot,
            name,
            guid,
            uri,
            fmu_type,
            logging_on,
            null_logger,
            null_functions,
        })
}

/// A null array pointer with a non-zero count, now and then.
fn null_arrays(deep: bool) -> impl Strategy<Value = bool> {
    proptest::bool::weighted(if deep { 0.002 } else { 0.03 })
}

/// `deep` weights the calls towards a valid run (set inputs, step, save and restore states), so that
/// the sequences reach far into stepping; otherwise every call is about as likely.
fn call(deep: bool) -> impl Strategy<Value = Call> {
    // The weight of a call that is forbidden or often invalid in step mode (none in a deep case).
    let w = |chaotic: u32| if deep { 0 } else { chaotic };
    let time = prop_oneof![
        if deep { 60 } else { 12 } => Just(Time::Current),
        1 => prop_oneof![Just(1e-3), Just(-1e-3), Just(1.0), Just(f64::NAN), Just(f64::INFINITY), Just(-1e300)]
            .prop_map(Time::Off),
    ];
    let step = prop_oneof![
        if deep { 60 } else { 12 } => (1..=5u8).prop_map(Step::Nominal),
        2 => prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(-1e-3),
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(1e300),
            Just(1.5e-3),
            Just(1e-3 / 3.0),
            Just(5e-324),
            Just(1e-12),
            Just(0.05),
        ]
        .prop_map(Step::Raw),
    ];
    let set_real = (target(), proptest::collection::vec((vr(deep), num(deep)), 0..8), null_arrays(deep));
    let set_int = (target(), proptest::collection::vec((vr(deep), num(deep)), 0..4), null_arrays(deep));
    let boolean = prop_oneof![Just(0), Just(1), Just(2), Just(-1), any::<i32>()];
    let set_bool = (target(), proptest::collection::vec((vr(deep), boolean), 0..4), null_arrays(deep));
    let set_str = (target(), proptest::collection::vec((vr(deep), text()), 0..3), null_arrays(deep));
    let setup = (
        target(),
        prop_oneof![4 => Just(None), 2 => Just(Some(1e-6)), 1 => special_f64().prop_map(Some)],
        prop_oneof![6 => Just(0.0), 2 => Just(1.5), 1 => special_f64()],
        prop_oneof![4 => Just(None), 2 => Just(Some(10.0)), 1 => Just(Some(0.01)), 1 => special_f64().prop_map(Some)],
    );
    weighted![
        w(3) => instantiate().prop_map(Call::Instantiate),
        w(2) => target().prop_map(Call::FreeInstance),
        1 => (target(), any::<bool>(), proptest::collection::vec(proptest::option::weighted(0.9, any::<u8>()), 0..4))
            .prop_map(|(t, on, c)| Call::SetDebugLogging(t, on, c)),
        w(6) => setup.prop_map(|(t, tol, start, stop)| Call::SetupExperiment(t, tol, start, stop)),
        w(8) => target().prop_map(Call::EnterInit),
        w(8) => target().prop_map(Call::ExitInit),
        w(2) => target().prop_map(Call::Terminate),
        w(3) => target().prop_map(Call::Reset),
        8 => (target(), vrs(deep), null_arrays(deep)).prop_map(|(t, v, n)| Call::GetReal(t, v, n)),
        w(2) => (target(), vrs(deep), null_arrays(deep)).prop_map(|(t, v, n)| Call::GetInteger(t, v, n)),
        w(2) => (target(), vrs(deep), null_arrays(deep)).prop_map(|(t, v, n)| Call::GetBoolean(t, v, n)),
        w(2) => (target(), vrs(deep), null_arrays(deep)).prop_map(|(t, v, n)| Call::GetString(t, v, n)),
        14 => set_real.prop_map(|(t, v, n)| Call::SetReal(t, v, n)),
        w(3) => set_int.prop_map(|(t, v, n)| Call::SetInteger(t, v, n)),
        w(3) => set_bool.prop_map(|(t, v, n)| Call::SetBoolean(t, v, n)),
        w(3) => set_str.prop_map(|(t, v, n)| Call::SetString(t, v, n)),
        24 => (target(), time, step, any::<bool>()).prop_map(|(t, c, h, n)| Call::DoStep(t, c, h, n)),
        w(1) => target().prop_map(Call::CancelStep),
        w(2) => (target(), 0..5u8, prop_oneof![0..4i32, any::<i32>()], proptest::bool::weighted(0.1))
            .prop_map(|(t, f, k, n)| Call::GetStatus(t, f, k, n)),
        4 => (target(), state_ref(deep)).prop_map(|(t, s)| Call::GetFmuState(t, s)),
        4 => (target(), state_ref(deep)).prop_map(|(t, s)| Call::SetFmuState(t, s)),
        2 => (target(), state_ref(deep)).prop_map(|(t, s)| Call::FreeFmuState(t, s)),
        1 => (target(), state_ref(deep)).prop_map(|(t, s)| Call::SerializedSize(t, s)),
        3 => (target(), state_ref(deep), weighted![4 => Just(0i8), w(1) => any::<i8>()])
            .prop_map(|(t, s, d)| Call::Serialize(t, s, d)),
        3 => (target(), bytes(deep), state_ref(deep)).prop_map(|(t, b, s)| Call::DeSerialize(t, b, s)),
        w(1) => (target(), 0..3u8).prop_map(|(t, k)| Call::Derivatives(t, k)),
        w(1) => (target(), 0..10u8).prop_map(|(t, k)| Call::ModelExchange(t, k)),
    ]
}

/// A case of up to `max_calls` calls on model `model` (of `n_models`).
pub fn case(model: usize, n_models: usize, max_calls: usize) -> impl Strategy<Value = Case> {
    // Half the cases chaotic from any start, half deep from step mode.
    let calls = prop_oneof![
        (0..3u8, proptest::collection::vec(call(false), 1..max_calls)),
        (Just(2u8), proptest::collection::vec(call(true), 1..max_calls)),
    ];
    (1..n_models, calls).prop_map(move |(d, (start, calls))| Case {
        model,
        start,
        other: (model + d) % n_models,
        calls,
    })
}
