//! Run-time values, in the language's units (mm, degrees), and their conversions to the SI
//! transforms of the motion layer.

use crate::ast::Program;
use crate::lsv;
use crate::types::Type;
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use soave_geom::rotation::EulerConvention;
use soave_robot::Transform;
use std::rc::Rc;

/// A POSITION: x, y, z [mm], e1, e2, e3 [deg] (ZYZ) and the configuration string.
#[derive(Debug, Clone, PartialEq)]
pub struct Pos {
    /// x, y, z [mm].
    pub xyz: [f64; 3],
    /// e1, e2, e3 [deg].
    pub e: [f64; 3],
    /// The configuration (`'S E W T1:n …'`; empty = nearest).
    pub cnfg: Rc<str>,
}

impl Pos {
    /// The identity pose `POS(0, 0, 0, 0, 0, 0, '')`.
    #[must_use]
    pub fn identity() -> Self {
        Pos {
            xyz: [0.0; 3],
            e: [0.0; 3],
            cnfg: Rc::from(""),
        }
    }
    /// As a transform with the translation in metres.
    #[must_use]
    pub fn to_transform(&self) -> Transform {
        let r = EulerConvention::Zyz.rotation([
            self.e[0].to_radians(),
            self.e[1].to_radians(),
            self.e[2].to_radians(),
        ]);
        Transform::from_parts(
            Translation3::new(self.xyz[0] * 1e-3, self.xyz[1] * 1e-3, self.xyz[2] * 1e-3),
            r,
        )
    }
    /// From a transform in metres (angles wrapped to (-180, 180], e2 in [0, 180]).
    #[must_use]
    pub fn from_transform(t: &Transform, cnfg: Rc<str>) -> Self {
        let a = EulerConvention::Zyz.angles(&t.rotation);
        let p = t.translation.vector * 1e3;
        Pos {
            xyz: [clean(p.x), clean(p.y), clean(p.z)],
            e: [
                clean(a[0].to_degrees()),
                clean(a[1].to_degrees()),
                clean(a[2].to_degrees()),
            ],
            cnfg,
        }
    }
    /// `self : other`: `other` expressed in the frame `self`. The configuration is the right
    /// operand's when it has one, else the left's.
    #[must_use]
    pub fn compose(&self, other: &Pos) -> Pos {
        let t = self.to_transform() * other.to_transform();
        let cnfg = if other.cnfg.is_empty() {
            self.cnfg.clone()
        } else {
            other.cnfg.clone()
        };
        Pos::from_transform(&t, cnfg)
    }
    /// The inverse frame (same configuration).
    #[must_use]
    pub fn inverse(&self) -> Pos {
        Pos::from_transform(&self.to_transform().inverse(), self.cnfg.clone())
    }
}

/// Rounds away the last-bit noise of a conversion (|x| < 1e-9 is 0; otherwise to 1e-9).
fn clean(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The frame with origin `orig`, x axis towards `x` and xy plane through `xy` (POS_FRAME).
///
/// # Errors
/// When the three points do not span a plane: a message.
pub fn frame(corner: &Pos, x: &Pos, xy: &Pos, orig: Option<&Pos>) -> Result<Pos, String> {
    let c = Vector3::from(corner.xyz);
    let ex = Vector3::from(x.xyz) - c;
    let exy = Vector3::from(xy.xyz) - c;
    let nx = ex.norm();
    if nx < 1e-9 {
        return Err("POS_FRAME: the x point coincides with the corner".into());
    }
    let ex = ex / nx;
    let ez = ex.cross(&exy);
    let nz = ez.norm();
    if nz < 1e-9 {
        return Err("POS_FRAME: the xy point lies on the x axis (no plane)".into());
    }
    let ez = ez / nz;
    let ey = ez.cross(&ex);
    let m = Matrix3::from_columns(&[ex, ey, ez]);
    let o = orig.map_or(corner.xyz, |p| p.xyz);
    let t = Transform::from_parts(
        Translation3::new(o[0] * 1e-3, o[1] * 1e-3, o[2] * 1e-3),
        Rotation3::from_matrix_unchecked(m),
    );
    Ok(Pos::from_transform(&t, Rc::from("")))
}

/// A value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Not yet assigned (R1 on reading).
    Uninit,
    /// INTEGER (kept in the 32-bit range).
    Int(i64),
    /// REAL.
    Real(f64),
    /// BOOLEAN.
    Bool(bool),
    /// STRING.
    Str(Rc<str>),
    /// VECTOR [mm].
    Vec3([f64; 3]),
    /// POSITION.
    Pos(Box<Pos>),
    /// JOINTPOS [deg or mm per axis].
    Jnt(Vec<f64>),
    /// XTNDPOS: the pose and the auxiliary axes (parse-only at run time).
    Xtnd(Box<(Pos, Vec<f64>)>),
    /// ARRAY (row-major; the dimensions are the type's).
    Array(Vec<Value>),
    /// RECORD or PATH node: the fields in declaration order.
    Record(Vec<Value>),
    /// PATH: the nodes (each a [`Value::Record`]).
    Path(Vec<Value>),
    /// SEMAPHORE: its count.
    Sem(i64),
}

impl Value {
    /// Stores `v` (already of this slot's type) here; an INTEGER or REAL over one of its own
    /// kind is written in place, without dropping a value.
    #[inline]
    pub fn set(&mut self, v: Value) {
        match (&mut *self, &v) {
            (Value::Int(d), Value::Int(n)) => *d = *n,
            (Value::Real(d), Value::Real(x)) => *d = *x,
            _ => *self = v,
        }
    }

    /// The initial value of a variable of type `t`: uninitialised scalars, arrays and records of
    /// uninitialised elements, empty paths, semaphores at 0.
    #[must_use]
    pub fn initial(t: &Type, program: &Program) -> Value {
        match t {
            Type::Array(a) => {
                let (el, dims) = &**a;
                let n: usize = dims.iter().map(|d| *d as usize).product();
                let e = Value::initial(el, program);
                Value::Array(vec![e; n])
            }
            Type::Record(i) | Type::Node(i) => Value::Record(
                program.types[*i]
                    .fields
                    .iter()
                    .map(|f| Value::initial(&f.resolved, program))
                    .collect(),
            ),
            Type::Path(_) => Value::Path(Vec::new()),
            Type::Semaphore => Value::Sem(0),
            _ => Value::Uninit,
        }
    }

    /// A taught value of the variable file.
    #[must_use]
    pub fn from_lsv(v: &lsv::Value) -> Value {
        match v {
            lsv::Value::Int(n) => Value::Int(*n),
            lsv::Value::Real(x) => Value::Real(*x),
            lsv::Value::Bool(b) => Value::Bool(*b),
            lsv::Value::Str(s) => Value::Str(Rc::from(s.as_str())),
            lsv::Value::Pos(p) => Value::Pos(Box::new(pos_of_lsv(p))),
            lsv::Value::Jnt(j) => Value::Jnt(j.clone()),
            lsv::Value::Xtnd(p, aux) => Value::Xtnd(Box::new((pos_of_lsv(p), aux.clone()))),
            lsv::Value::Uninit => Value::Uninit,
        }
    }

    /// The value converted for storing into a place of type `t`: INTEGER to REAL, a STRING cut
    /// to the declared length.
    #[must_use]
    #[inline]
    pub fn coerce(self, t: &Type) -> Value {
        match (t, self) {
            (Type::Real, Value::Int(n)) => Value::Real(n as f64),
            (Type::String(n), Value::Str(s)) if s.chars().count() > *n as usize => {
                Value::Str(Rc::from(s.chars().take(*n as usize).collect::<String>()))
            }
            (_, v) => v,
        }
    }

    /// The value as a REAL (INTEGER converted).
    #[must_use]
    pub fn num(&self) -> Option<f64> {
        match self {
            Value::Int(n) => Some(*n as f64),
            Value::Real(x) => Some(*x),
            _ => None,
        }
    }

    /// How WRITE prints it.
    #[must_use]
    pub fn display(&self) -> String {
        match self {
            Value::Uninit => "*******".into(),
            Value::Int(n) => n.to_string(),
            Value::Real(x) => real_text(*x),
            Value::Bool(b) => if *b { "TRUE" } else { "FALSE" }.into(),
            Value::Str(s) => s.to_string(),
            Value::Vec3(v) => format!(
                "VEC({}, {}, {})",
                real_text(v[0]),
                real_text(v[1]),
                real_text(v[2])
            ),
            Value::Pos(p) => pos_text(p),
            Value::Jnt(j) => {
                let items: Vec<String> = j.iter().map(|x| real_text(*x)).collect();
                format!("{{{}}}", items.join(", "))
            }
            Value::Xtnd(x) => pos_text(&x.0),
            Value::Array(_) => "ARRAY".into(),
            Value::Record(_) => "RECORD".into(),
            Value::Path(p) => format!("PATH of {} nodes", p.len()),
            Value::Sem(n) => format!("SEMAPHORE {n}"),
        }
    }
}

fn pos_text(p: &Pos) -> String {
    format!(
        "POS({}, {}, {}, {}, {}, {}, '{}')",
        real_text(p.xyz[0]),
        real_text(p.xyz[1]),
        real_text(p.xyz[2]),
        real_text(p.e[0]),
        real_text(p.e[1]),
        real_text(p.e[2]),
        p.cnfg
    )
}

/// A REAL as WRITE prints it: the shortest text that reads back the same, with a decimal
/// point (`2.0`, `0.1`, `1e-7`).
#[must_use]
pub fn real_text(x: f64) -> String {
    let s = format!("{x}");
    if x.is_finite() && !s.contains(['.', 'e', 'E']) {
        format!("{s}.0")
    } else {
        s
    }
}

fn pos_of_lsv(p: &lsv::PosValue) -> Pos {
    Pos {
        xyz: [p.xyzaer[0], p.xyzaer[1], p.xyzaer[2]],
        e: [p.xyzaer[3], p.xyzaer[4], p.xyzaer[5]],
        cnfg: Rc::from(p.cnfg.as_str()),
    }
}

/// Whether a variable of type `t` can take its value from the variable file.
#[must_use]
pub fn file_type(t: &Type) -> bool {
    matches!(
        t,
        Type::Integer
            | Type::Real
            | Type::Boolean
            | Type::String(_)
            | Type::Position
            | Type::JointPos(_)
            | Type::XtndPos(_)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn composition_is_the_frame_product() {
        let frame = Pos {
            xyz: [100.0, 0.0, 0.0],
            e: [90.0, 0.0, 0.0],
            cnfg: Rc::from(""),
        };
        let p = Pos {
            xyz: [10.0, 0.0, 0.0],
            e: [0.0, 0.0, 0.0],
            cnfg: Rc::from("S"),
        };
        let c = frame.compose(&p);
        // x of p along the frame's y (rotated 90 degrees about z).
        assert_eq!(c.xyz, [100.0, 10.0, 0.0]);
        assert_eq!(&*c.cnfg, "S");
        let back = c.compose(&p.inverse());
        assert_eq!(back.xyz, [100.0, 0.0, 0.0]);
        assert_eq!(real_text(2.0), "2.0");
        assert_eq!(real_text(0.25), "0.25");
    }
}
