//! From TOML text to the raw schema: syntax, unknown keys, missing keys and value types.
//!
//! The text is parsed with `toml`'s spanned document parser ([`toml::de::DeTable`]), so every key and
//! value keeps its byte span, and then walked by hand against the schema of `CONTRACTS.md` section 1.
//! This is the "own unknown-key pass": it sees every key of every table, so a misspelt key is always
//! reported (with the nearest valid name), and a type error names the field by its TOML path instead of
//! a serde type name. Range and geometry checks come later, in [`crate::io::check`].

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::io::errors::{nearest_name, LineIndex, Place, WorldError};
use crate::io::schema::*;

type Result<T> = std::result::Result<T, WorldError>;
type Value<'i> = Spanned<DeValue<'i>>;

/// Parses `text` into the raw schema.
pub(crate) fn read(text: &str, lines: &LineIndex<'_>) -> Result<RawWorld> {
    let doc = DeTable::parse(text).map_err(|e| WorldError::Syntax {
        at: e.span().map_or_else(|| lines.file(), |s| lines.span(&s)),
        message: e.message().trim_end_matches('.').to_string(),
    })?;
    let root = Tab {
        table: doc.get_ref(),
        path: String::new(),
        section: "the top level".into(),
        place: lines.file(),
    };
    Reader { lines }.world(&root)
}

/// A TOML table being read, with its path for messages.
struct Tab<'t, 'i> {
    table: &'t DeTable<'i>,
    /// TOML path of the table ("" at the top level).
    path: String,
    /// How messages name it: `[robot]`, `obstacles[2]`, `the top level`.
    section: String,
    /// Where a missing key of this table is reported.
    place: Place,
}

impl<'t, 'i> Tab<'t, 'i> {
    fn get(&self, key: &str) -> Option<&'t Value<'i>> {
        self.table.get(key)
    }

    fn field(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }
}

struct Reader<'a> {
    lines: &'a LineIndex<'a>,
}

impl Reader<'_> {
    fn world(&self, root: &Tab<'_, '_>) -> Result<RawWorld> {
        self.check_keys(root, TOP_KEYS)?;
        let name = root.get("name").map(|v| self.string(v, "name")).transpose()?;
        let bounds = match root.get("bounds") {
            Some(v) => Some(self.bounds(v)?),
            None => None,
        };
        let robot = match root.get("robot") {
            Some(v) => self.robot(&self.table(v, "robot")?)?,
            None => RawRobot::default(),
        };
        let (cost, cost_span) = match root.get("cost") {
            Some(v) => (self.cost(&self.table(v, "cost")?)?, Some(v.span())),
            None => (RawCost::default(), None),
        };
        let planner = match root.get("planner") {
            Some(v) => self.planner(&self.table(v, "planner")?)?,
            None => RawPlanner::default(),
        };
        let obstacles = match root.get("obstacles") {
            Some(v) => self
                .table_array(v, "obstacles")?
                .iter()
                .map(|t| self.obstacle(t))
                .collect::<Result<_>>()?,
            None => Vec::new(),
        };
        let occupancy = match root.get("occupancy") {
            Some(v) => self
                .table_array(v, "occupancy")?
                .iter()
                .map(|t| self.occupancy(t))
                .collect::<Result<_>>()?,
            None => Vec::new(),
        };
        let (landmarks, landmarks_span) = match root.get("landmarks") {
            Some(v) => (
                self.table_array(v, "landmarks")?
                    .iter()
                    .map(|t| self.landmark(t))
                    .collect::<Result<_>>()?,
                Some(v.span()),
            ),
            None => (Vec::new(), None),
        };
        let mission = match root.get("mission") {
            Some(v) => self.mission(&self.table(v, "mission")?, v.span())?,
            None => {
                return Err(WorldError::MissingField {
                    at: root.place.clone(),
                    field: "mission".into(),
                    note: "add a [mission] table with start = \"LANDMARK\"".into(),
                })
            }
        };
        Ok(RawWorld {
            name,
            bounds,
            robot,
            cost,
            cost_span,
            planner,
            obstacles,
            occupancy,
            landmarks,
            landmarks_span,
            mission,
        })
    }

    fn bounds(&self, v: &Value<'_>) -> Result<Spanned<RawBounds>> {
        let t = self.table(v, "bounds")?;
        self.check_keys(&t, BOUNDS_KEYS)?;
        let min = self.point(self.require(&t, "min")?, &t.field("min"))?;
        let max = self.point(self.require(&t, "max")?, &t.field("max"))?;
        Ok(Spanned::new(v.span(), RawBounds { min, max }))
    }

    fn robot(&self, t: &Tab<'_, '_>) -> Result<RawRobot> {
        self.check_keys(t, ROBOT_KEYS)?;
        Ok(RawRobot {
            radius: self.opt(t, "radius", Self::num)?,
            speed: self.opt(t, "speed", Self::num)?,
            sensor_range: self.opt(t, "sensor_range", Self::num)?,
            sensor_rays: self.opt(t, "sensor_rays", Self::whole)?,
            sensor_cell: self.opt(t, "sensor_cell", Self::num)?,
            sensor_noise: self.opt(t, "sensor_noise", Self::num)?,
            scan_rate: self.opt(t, "scan_rate", Self::num)?,
            braking: self.opt(t, "braking", Self::num)?,
            kinematics: self.opt(t, "kinematics", Self::string)?,
            max_turn_rate: self.opt(t, "max_turn_rate", Self::num)?,
            accel: self.opt(t, "accel", Self::num)?,
            control_rate: self.opt(t, "control_rate", Self::num)?,
        })
    }

    fn cost(&self, t: &Tab<'_, '_>) -> Result<RawCost> {
        self.check_keys(t, COST_KEYS)?;
        Ok(RawCost {
            w_a: self.opt(t, "w_a", Self::num)?,
            w_b: self.opt(t, "w_b", Self::num)?,
            resolution: self.opt(t, "resolution", Self::num)?,
        })
    }

    fn planner(&self, t: &Tab<'_, '_>) -> Result<RawPlanner> {
        self.check_keys(t, PLANNER_KEYS)?;
        Ok(RawPlanner {
            seed: self.opt(t, "seed", Self::whole)?,
            eta_a: self.opt(t, "eta_a", Self::num)?,
            eta_d: self.opt(t, "eta_d", Self::num)?,
        })
    }

    fn obstacle(&self, t: &Spanned<Tab<'_, '_>>) -> Result<Spanned<RawObstacle>> {
        let tab = t.get_ref();
        // The shape decides which keys are allowed, so read it first; an unknown key elsewhere in a
        // table without a valid shape is reported after the shape problem.
        let shape_v = self.require(tab, "shape")?;
        let shape_name = self.string(shape_v, &tab.field("shape"))?;
        let allowed = match shape_name.get_ref().as_str() {
            "rect" => RECT_KEYS,
            "circle" => CIRCLE_KEYS,
            "polygon" => POLYGON_KEYS,
            other => {
                return Err(WorldError::BadChoice {
                    at: self.lines.span(&shape_v.span()),
                    field: tab.field("shape"),
                    found: other.to_string(),
                    allowed: SHAPES,
                    suggestion: nearest_name(other, SHAPES.iter().copied()),
                })
            }
        };
        self.check_keys(tab, allowed)?;
        let shape = match shape_name.get_ref().as_str() {
            "rect" => RawShape::Rect {
                min: self.point(self.require(tab, "min")?, &tab.field("min"))?,
                max: self.point(self.require(tab, "max")?, &tab.field("max"))?,
            },
            "circle" => RawShape::Circle {
                center: self.point(self.require(tab, "center")?, &tab.field("center"))?,
                radius: self.num(self.require(tab, "radius")?, &tab.field("radius"))?,
            },
            _ => RawShape::Polygon {
                points: self.points(self.require(tab, "points")?, &tab.field("points"))?,
            },
        };
        let known_v = self.opt(tab, "known", Self::boolean)?;
        let known = known_v.as_ref().is_none_or(|b| *b.get_ref());
        Ok(Spanned::new(
            t.span(),
            RawObstacle {
                shape,
                known,
                known_span: known_v.map(|b| b.span()),
                present: self.opt(tab, "present", Self::nums)?,
                route: self.opt(tab, "route", Self::points)?,
                speed: self.opt(tab, "speed", Self::num)?,
            },
        ))
    }

    fn occupancy(&self, t: &Spanned<Tab<'_, '_>>) -> Result<Spanned<RawOccupancy>> {
        let tab = t.get_ref();
        self.check_keys(tab, OCCUPANCY_KEYS)?;
        let map = self.string(self.require(tab, "map")?, &tab.field("map"))?;
        let known = self.opt(tab, "known", Self::boolean)?.is_none_or(|b| *b.get_ref());
        let semantics = self.opt(tab, "semantics", Self::string)?;
        Ok(Spanned::new(t.span(), RawOccupancy { map, known, semantics }))
    }

    fn landmark(&self, t: &Spanned<Tab<'_, '_>>) -> Result<Spanned<RawLandmark>> {
        let tab = t.get_ref();
        self.check_keys(tab, LANDMARK_KEYS)?;
        let name = self.string(self.require(tab, "name")?, &tab.field("name"))?;
        let at = self.point(self.require(tab, "at")?, &tab.field("at"))?;
        let tasks = match tab.get("tasks") {
            Some(v) => self.string_list(v, &tab.field("tasks"))?,
            None => Vec::new(),
        };
        Ok(Spanned::new(t.span(), RawLandmark { name, at, tasks }))
    }

    fn mission(&self, t: &Tab<'_, '_>, span: Range<usize>) -> Result<Spanned<RawMission>> {
        self.check_keys(t, MISSION_KEYS)?;
        let start = self.string(self.require(t, "start")?, &t.field("start"))?;
        let goal = self.opt(t, "goal", Self::string)?;
        let start_heading = self.opt(t, "start_heading", Self::num)?;
        Ok(Spanned::new(
            span,
            RawMission {
                start,
                goal,
                start_heading,
            },
        ))
    }

    // ---- Structure -----------------------------------------------------------------------------------

    /// Rejects the first key (in file order) of `t` that `allowed` does not list.
    fn check_keys(&self, t: &Tab<'_, '_>, allowed: &'static [&'static str]) -> Result<()> {
        let unknown = t
            .table
            .keys()
            .filter(|k| !allowed.contains(&k.get_ref().as_ref()))
            .min_by_key(|k| k.span().start);
        match unknown {
            None => Ok(()),
            Some(key) => Err(WorldError::UnknownField {
                at: self.lines.span(&key.span()),
                field: key.get_ref().to_string(),
                section: t.section.clone(),
                suggestion: nearest_name(key.get_ref(), allowed.iter().copied()),
                allowed,
            }),
        }
    }

    fn require<'t, 'i>(&self, t: &Tab<'t, 'i>, key: &str) -> Result<&'t Value<'i>> {
        t.get(key).ok_or_else(|| WorldError::MissingField {
            at: t.place.clone(),
            field: t.field(key),
            note: if t.path.is_empty() {
                String::new()
            } else {
                format!("required in {}", t.section)
            },
        })
    }

    /// Reads the optional key `key` of `t` with `read`.
    fn opt<T>(
        &self,
        t: &Tab<'_, '_>,
        key: &str,
        read: impl Fn(&Self, &Value<'_>, &str) -> Result<Spanned<T>>,
    ) -> Result<Option<Spanned<T>>> {
        t.get(key).map(|v| read(self, v, &t.field(key))).transpose()
    }

    /// A table value (a `[section]` or an inline table).
    fn table<'t, 'i>(&self, v: &'t Value<'i>, path: &str) -> Result<Tab<'t, 'i>> {
        match v.get_ref() {
            DeValue::Table(table) => Ok(Tab {
                table,
                path: path.to_string(),
                section: format!("[{path}]"),
                place: self.lines.span(&v.span()),
            }),
            _ => Err(self.wrong_type(v, path, &format!("a table ([{path}])"))),
        }
    }

    /// An array of tables (`[[obstacles]]` entries or an array of inline tables).
    fn table_array<'t, 'i>(&self, v: &'t Value<'i>, path: &str) -> Result<Vec<Spanned<Tab<'t, 'i>>>> {
        let expected = format!("an array of tables ([[{path}]] entries)");
        let DeValue::Array(items) = v.get_ref() else {
            return Err(self.wrong_type(v, path, &expected));
        };
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let item_path = format!("{path}[{i}]");
                match item.get_ref() {
                    DeValue::Table(table) => Ok(Spanned::new(
                        item.span(),
                        Tab {
                            table,
                            path: item_path.clone(),
                            section: item_path,
                            place: self.lines.span(&item.span()),
                        },
                    )),
                    _ => Err(self.wrong_type(item, &item_path, "a table")),
                }
            })
            .collect()
    }

    // ---- Leaves --------------------------------------------------------------------------------------

    fn num(&self, v: &Value<'_>, field: &str) -> Result<Spanned<Num>> {
        let literal = self.lines.literal(&v.span());
        let value = match v.get_ref() {
            DeValue::Integer(i) if i.radix() == 10 => i.as_str().parse::<f64>().unwrap_or(f64::NAN),
            DeValue::Integer(i) => u128::from_str_radix(i.as_str(), i.radix()).map_or(f64::INFINITY, |u| u as f64),
            // The parser hands over the float in Rust's syntax (`nan`, `inf` and exponents included).
            DeValue::Float(f) => f.as_str().parse::<f64>().unwrap_or(f64::NAN),
            _ => return Err(self.wrong_type(v, field, "a number")),
        };
        Ok(Spanned::new(v.span(), Num { value, literal }))
    }

    fn whole(&self, v: &Value<'_>, field: &str) -> Result<Spanned<Whole>> {
        let literal = self.lines.literal(&v.span());
        let value = match v.get_ref() {
            DeValue::Integer(i) => i128::from_str_radix(i.as_str(), i.radix()).ok(),
            DeValue::Float(f) => {
                let x = f.as_str().parse::<f64>().unwrap_or(f64::NAN);
                if !x.is_finite() {
                    return Err(WorldError::NotFinite {
                        at: self.lines.span(&v.span()),
                        field: field.into(),
                        literal,
                    });
                }
                // A float is a whole number only without a fraction.
                if x.fract() != 0.0 {
                    return Err(WorldError::WrongType {
                        at: self.lines.span(&v.span()),
                        field: field.into(),
                        expected: "a whole number".into(),
                        found: literal,
                    });
                }
                // Above 2^53 a float no longer counts exactly: too large for any whole-number field (the
                // range check then reports it). Below, the conversion is exact.
                (x.abs() <= 9_007_199_254_740_992.0).then_some(x as i128)
            }
            _ => return Err(self.wrong_type(v, field, "a whole number")),
        };
        Ok(Spanned::new(v.span(), Whole { value, literal }))
    }

    fn string(&self, v: &Value<'_>, field: &str) -> Result<Spanned<String>> {
        match v.get_ref() {
            DeValue::String(s) => Ok(Spanned::new(v.span(), s.to_string())),
            _ => Err(self.wrong_type(v, field, "a string")),
        }
    }

    fn boolean(&self, v: &Value<'_>, field: &str) -> Result<Spanned<bool>> {
        match v.get_ref() {
            DeValue::Boolean(b) => Ok(Spanned::new(v.span(), *b)),
            _ => Err(self.wrong_type(v, field, "true or false")),
        }
    }

    fn point(&self, v: &Value<'_>, field: &str) -> Result<Spanned<RawPoint>> {
        let expected = "an [x, y] pair of numbers";
        match v.get_ref() {
            DeValue::Array(items) if items.len() == 2 => {
                let x = self.num(&items[0], &format!("{field}[0]"))?;
                let y = self.num(&items[1], &format!("{field}[1]"))?;
                Ok(Spanned::new(v.span(), RawPoint { x, y }))
            }
            _ => Err(self.wrong_type(v, field, expected)),
        }
    }

    fn points(&self, v: &Value<'_>, field: &str) -> Result<Spanned<Vec<Spanned<RawPoint>>>> {
        match v.get_ref() {
            DeValue::Array(items) => {
                let pts = items
                    .iter()
                    .enumerate()
                    .map(|(i, p)| self.point(p, &format!("{field}[{i}]")))
                    .collect::<Result<_>>()?;
                Ok(Spanned::new(v.span(), pts))
            }
            _ => Err(self.wrong_type(v, field, "an array of [x, y] points")),
        }
    }

    fn nums(&self, v: &Value<'_>, field: &str) -> Result<Spanned<Vec<Spanned<Num>>>> {
        match v.get_ref() {
            DeValue::Array(items) => {
                let xs = items
                    .iter()
                    .enumerate()
                    .map(|(i, x)| self.num(x, &format!("{field}[{i}]")))
                    .collect::<Result<_>>()?;
                Ok(Spanned::new(v.span(), xs))
            }
            _ => Err(self.wrong_type(v, field, "an array of one or two times ([t0] or [t0, t1])")),
        }
    }

    fn string_list(&self, v: &Value<'_>, field: &str) -> Result<Vec<Spanned<String>>> {
        match v.get_ref() {
            DeValue::Array(items) => items
                .iter()
                .enumerate()
                .map(|(i, s)| self.string(s, &format!("{field}[{i}]")))
                .collect(),
            _ => Err(self.wrong_type(v, field, "an array of task names (strings)")),
        }
    }

    fn wrong_type(&self, v: &Value<'_>, field: &str, expected: &str) -> WorldError {
        WorldError::WrongType {
            at: self.lines.span(&v.span()),
            field: field.to_string(),
            expected: expected.to_string(),
            found: describe(v.get_ref(), &self.lines.literal(&v.span())),
        }
    }
}

/// `the string "abc"`, `an array of 3 items`, ... for type errors.
fn describe(v: &DeValue<'_>, literal: &str) -> String {
    let short = if literal.chars().count() > 40 {
        format!("{}...", literal.chars().take(40).collect::<String>())
    } else {
        literal.to_string()
    };
    match v {
        DeValue::String(_) => format!("the string {short}"),
        DeValue::Integer(_) => format!("the integer {short}"),
        DeValue::Float(_) => format!("the number {short}"),
        DeValue::Boolean(b) => format!("the boolean {b}"),
        DeValue::Datetime(_) => format!("the date-time {short}"),
        DeValue::Array(a) if a.len() == 1 => "an array of 1 item".to_string(),
        DeValue::Array(a) => format!("an array of {} items", a.len()),
        DeValue::Table(_) => "a table".to_string(),
    }
}
