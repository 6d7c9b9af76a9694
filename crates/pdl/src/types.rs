//! The types of the subset (spec §4) and their compatibility.

use std::fmt;

/// A checked type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Type {
    /// Not yet checked (parser output).
    Unknown,
    /// The type of an expression that already has an error: compatible with everything, so that
    /// one mistake gives one diagnostic.
    Error,
    /// No value (a procedure call).
    Void,
    /// 32-bit signed integer.
    Integer,
    /// Real (double in the interpreter).
    Real,
    /// TRUE/FALSE (ON/OFF).
    Boolean,
    /// A string of at most this many characters.
    String(u32),
    /// x, y, z [mm].
    Vector,
    /// x, y, z [mm], e1, e2, e3 [deg], configuration string.
    Position,
    /// Joint values of an arm (`None`: the default arm).
    JointPos(Option<u32>),
    /// Extended position (parse-only).
    XtndPos(Option<u32>),
    /// `{e1, …, en}` of numbers: assignable to a JOINTPOS.
    Aggregate(u32),
    /// ARRAY[dims] OF element: `(element, dims)`, boxed so that every expression's type stays
    /// small.
    Array(Box<(Type, Vec<u32>)>),
    /// A RECORD: index into the program's types.
    Record(usize),
    /// A PATH node of a NODEDEF: index into the program's types.
    Node(usize),
    /// `p.NODE` of a PATH: indexable by node number.
    NodeList(usize),
    /// PATH OF nodedef: index into the program's types.
    Path(usize),
    /// SEMAPHORE.
    Semaphore,
    /// `$ARM_DATA[n]` (fields CAL_SYS and the arm overrides).
    ArmData,
}

impl Type {
    /// INTEGER or REAL (or an error).
    #[must_use]
    pub fn is_numeric(&self) -> bool {
        matches!(self, Type::Integer | Type::Real | Type::Error)
    }
    /// Whether this is the error type (or not yet known).
    #[must_use]
    pub fn is_error(&self) -> bool {
        matches!(self, Type::Error | Type::Unknown)
    }
    /// Whether a value of type `v` may be stored in a variable of this type (§4): INTEGER to
    /// REAL implicitly, any STRING to a STRING (truncated), a numeric `{…}` to a JOINTPOS,
    /// JOINTPOS of the default arm and of a named arm to each other.
    #[must_use]
    pub fn accepts(&self, v: &Type) -> bool {
        if self.is_error() || v.is_error() {
            return true;
        }
        match (self, v) {
            (Type::Real, Type::Integer) => true,
            (Type::String(_), Type::String(_)) => true,
            (Type::JointPos(_), Type::Aggregate(n)) => *n <= 10,
            (Type::JointPos(a), Type::JointPos(b)) => a.is_none() || b.is_none() || a == b,
            (Type::XtndPos(a), Type::XtndPos(b)) => a.is_none() || b.is_none() || a == b,
            (a, b) => a == b,
        }
    }
    /// Whether this is a motion destination: POSITION, JOINTPOS, XTNDPOS or `{…}`.
    #[must_use]
    pub fn is_destination(&self) -> bool {
        matches!(
            self,
            Type::Position | Type::JointPos(_) | Type::XtndPos(_) | Type::Aggregate(_)
        ) || self.is_error()
    }
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Type::Unknown | Type::Error => f.write_str("(unknown)"),
            Type::Void => f.write_str("no value"),
            Type::Integer => f.write_str("INTEGER"),
            Type::Real => f.write_str("REAL"),
            Type::Boolean => f.write_str("BOOLEAN"),
            Type::String(n) => write!(f, "STRING[{n}]"),
            Type::Vector => f.write_str("VECTOR"),
            Type::Position => f.write_str("POSITION"),
            Type::JointPos(None) => f.write_str("JOINTPOS"),
            Type::JointPos(Some(a)) => write!(f, "JOINTPOS FOR ARM[{a}]"),
            Type::XtndPos(None) => f.write_str("XTNDPOS"),
            Type::XtndPos(Some(a)) => write!(f, "XTNDPOS FOR ARM[{a}]"),
            Type::Aggregate(n) => write!(f, "a list of {n} values"),
            Type::Array(a) => {
                let (t, d) = &**a;
                let dims: Vec<String> = d.iter().map(u32::to_string).collect();
                write!(f, "ARRAY[{}] OF {t}", dims.join(", "))
            }
            Type::Record(_) => f.write_str("RECORD"),
            Type::Node(_) => f.write_str("PATH node"),
            Type::NodeList(_) => f.write_str("PATH nodes"),
            Type::Path(_) => f.write_str("PATH"),
            Type::Semaphore => f.write_str("SEMAPHORE"),
            Type::ArmData => f.write_str("$ARM_DATA entry"),
        }
    }
}
