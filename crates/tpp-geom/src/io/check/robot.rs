//! The checks of `[robot]`: the disc, its laser, its braking, and how its body moves.

use toml::Spanned;

use super::{Checker, Result};
use crate::io::errors::{nearest_name, WorldError};
use crate::io::limits::{self, MAX_SCAN_RATE};
use crate::io::schema::{Num, RawRobot};
use crate::math::Real;
use crate::world::{Kinematics, Robot};

/// The highest `robot.control_rate`, Hz.
const MAX_CONTROL_RATE: Real = 1000.0;

impl Checker<'_> {
    pub(super) fn robot(&self, r: &RawRobot) -> Result<Robot> {
        let d = Robot::default();
        let braking = self.positive(&r.braking, "robot.braking", d.braking)?;
        Ok(Robot {
            radius: self.positive(&r.radius, "robot.radius", d.radius)?,
            speed: self.positive(&r.speed, "robot.speed", d.speed)?,
            sensor_range: self.positive(&r.sensor_range, "robot.sensor_range", d.sensor_range)?,
            sensor_rays: match &r.sensor_rays {
                None => d.sensor_rays,
                Some(w) => match w.get_ref().value.and_then(|v| u32::try_from(v).ok()) {
                    Some(v) if (1..=limits::MAX_SENSOR_RAYS).contains(&v) => v,
                    _ => {
                        return Err(self.out_of_range(
                            w.span(),
                            "robot.sensor_rays",
                            "a whole number in [1, 100000] (the limit is 100,000 rays)",
                            &w.get_ref().literal,
                        ))
                    }
                },
            },
            sensor_cell: self.positive(&r.sensor_cell, "robot.sensor_cell", d.sensor_cell)?,
            sensor_noise: self.non_negative(&r.sensor_noise, "robot.sensor_noise", d.sensor_noise)?,
            scan_rate: self.scan_rate(&r.scan_rate, d.scan_rate)?,
            braking,
            kinematics: self.kinematics(r)?,
            max_turn_rate: self.positive(&r.max_turn_rate, "robot.max_turn_rate", d.max_turn_rate)?,
            accel: self.positive(&r.accel, "robot.accel", braking)?,
            control_rate: self.control_rate(&r.control_rate, d.control_rate)?,
        })
    }

    /// `robot.scan_rate`: > 0 and at most [`MAX_SCAN_RATE`].
    fn scan_rate(&self, n: &Option<Spanned<Num>>, default: Real) -> Result<Real> {
        let v = self.positive(n, "robot.scan_rate", default)?;
        match n {
            Some(n) if v > MAX_SCAN_RATE => {
                Err(self.out_of_range(n.span(), "robot.scan_rate", "> 0 and at most 100", &n.get_ref().literal))
            }
            _ => Ok(v),
        }
    }

    /// `robot.kinematics`: one of [`Kinematics::NAMES`] (default `point`).
    fn kinematics(&self, r: &RawRobot) -> Result<Kinematics> {
        let Some(k) = &r.kinematics else {
            return Ok(Kinematics::default());
        };
        Kinematics::from_name(k.get_ref()).ok_or_else(|| WorldError::BadChoice {
            at: self.lines.span(&k.span()),
            field: "robot.kinematics".to_string(),
            found: k.get_ref().clone(),
            allowed: Kinematics::NAMES,
            suggestion: nearest_name(k.get_ref(), Kinematics::NAMES.iter().copied()),
        })
    }

    /// `robot.control_rate`: > 0 and at most [`MAX_CONTROL_RATE`].
    fn control_rate(&self, n: &Option<Spanned<Num>>, default: Real) -> Result<Real> {
        let v = self.positive(n, "robot.control_rate", default)?;
        match n {
            Some(n) if v > MAX_CONTROL_RATE => Err(self.out_of_range(
                n.span(),
                "robot.control_rate",
                "> 0 and at most 1000",
                &n.get_ref().literal,
            )),
            _ => Ok(v),
        }
    }
}
