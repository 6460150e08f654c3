//! The obstacles as parry3d shapes at their poses: the nearest point of
//! one to a vehicle's centre (the narrow phase of a vehicle's sphere
//! against it) and a ray's first hit. parry speaks glam; the conversions
//! to and from nalgebra are here only.

use nalgebra::Vector3;
use parry3d_f64::math::{Pose, Rot3, Vector};
use parry3d_f64::query::{PointProjection, PointQuery, Ray, RayCast};
use parry3d_f64::shape::{Ball, Cuboid, Cylinder};
use quatcopter_scenario::airspace::{Obstacle, Solid};

fn glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// parry's shape of a solid.
#[derive(Debug, Clone, Copy)]
enum Form {
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Ball(Ball),
}

impl Form {
    fn project_point(&self, pose: &Pose, p: Vector) -> PointProjection {
        match self {
            Self::Cuboid(s) => s.project_point(pose, p, false),
            Self::Cylinder(s) => s.project_point(pose, p, false),
            Self::Ball(s) => s.project_point(pose, p, false),
        }
    }

    fn cast_ray(&self, pose: &Pose, ray: &Ray, max: f64) -> Option<f64> {
        match self {
            Self::Cuboid(s) => s.cast_ray(pose, ray, max, true),
            Self::Cylinder(s) => s.cast_ray(pose, ray, max, true),
            Self::Ball(s) => s.cast_ray(pose, ray, max, true),
        }
    }
}

/// One obstacle, ready for queries.
#[derive(Debug, Clone)]
pub struct Body {
    shape: Form,
    /// Its rotation (the yaw; a cylinder's axis turned from y to z).
    rotation: Rot3,
    /// The obstacle it is.
    pub obstacle: Obstacle,
}

/// Where a vehicle's centre is against an obstacle.
#[derive(Debug, Clone, Copy)]
pub struct Nearest {
    /// The nearest point of the obstacle's surface, m.
    pub point: Vector3<f64>,
    /// Whether the centre is inside it.
    pub inside: bool,
}

impl Body {
    /// `obstacle` as a parry shape.
    #[must_use]
    pub fn new(obstacle: Obstacle) -> Self {
        let yaw = Rot3::from_rotation_z(obstacle.yaw);
        let (shape, rotation) = match obstacle.solid {
            Solid::Box { size } => (
                Form::Cuboid(Cuboid::new(Vector::new(
                    0.5 * size[0],
                    0.5 * size[1],
                    0.5 * size[2],
                ))),
                yaw,
            ),
            // parry's cylinder stands along its y axis: turned onto z.
            Solid::Cylinder { radius, height } => (
                Form::Cylinder(Cylinder::new(0.5 * height, radius)),
                yaw * Rot3::from_rotation_x(core::f64::consts::FRAC_PI_2),
            ),
            Solid::Sphere { radius } => (Form::Ball(Ball::new(radius)), yaw),
        };
        Self {
            shape,
            rotation,
            obstacle,
        }
    }

    fn pose(&self, t: f64) -> Pose {
        Pose::from_parts(glam(&self.obstacle.centre(t)), self.rotation)
    }

    /// The nearest surface point to `p` at time `t` (s).
    #[must_use]
    pub fn nearest(&self, p: &Vector3<f64>, t: f64) -> Nearest {
        let pr = self.shape.project_point(&self.pose(t), glam(p));
        Nearest {
            point: na(pr.point),
            inside: pr.is_inside,
        }
    }

    /// The distance along the unit ray from `origin` in `direction` to its
    /// first hit at time `t`, within `max` (m).
    #[must_use]
    pub fn ray(
        &self,
        origin: &Vector3<f64>,
        direction: &Vector3<f64>,
        max: f64,
        t: f64,
    ) -> Option<f64> {
        let ray = Ray::new(glam(origin), glam(direction));
        self.shape.cast_ray(&self.pose(t), &ray, max)
    }

    /// Its top's height at time `t` and whether `p`'s horizontal position
    /// is over it (a box's or a cylinder's top face; a sphere has none).
    #[must_use]
    pub fn over_top(&self, p: &Vector3<f64>, t: f64) -> Option<f64> {
        let c = self.obstacle.centre(t);
        let top = c.z + self.obstacle.solid.half_height();
        let d = p - c;
        let (s, co) = self.obstacle.yaw.sin_cos();
        let (x, y) = (co * d.x + s * d.y, -s * d.x + co * d.y);
        let over = match self.obstacle.solid {
            Solid::Box { size } => x.abs() <= 0.5 * size[0] && y.abs() <= 0.5 * size[1],
            Solid::Cylinder { radius, .. } => x.hypot(y) <= radius,
            Solid::Sphere { .. } => false,
        };
        over.then_some(top)
    }
}

/// The distance along a unit ray from `origin` in `direction` to a sphere
/// of `radius` at `centre`, within `max` (m) (a vehicle seen by another's
/// ranger: parry's ball).
#[must_use]
pub fn ray_to_sphere(
    origin: &Vector3<f64>,
    direction: &Vector3<f64>,
    centre: &Vector3<f64>,
    radius: f64,
    max: f64,
) -> Option<f64> {
    let ray = Ray::new(glam(origin), glam(direction));
    Ball::new(radius).cast_ray(&Pose::from_translation(glam(centre)), &ray, max, true)
}
