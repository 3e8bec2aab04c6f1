//! The perspective pinhole camera: primary rays for pixels, and the inverse (projection) for
//! point sprites.
//!
//! Image coordinates are continuous pixels: (0, 0) is the top-left corner of the image, pixel
//! `(i, j)` covers `[i, i+1) × [j, j+1)` and its centre is `(i + ½, j + ½)`; y grows downwards.

use super::error::RenderError;
use super::height_field::HeightFieldView;
use super::vector::Vec3;

/// A perspective camera: a position, an orthonormal frame and a vertical field of view.
///
/// ```
/// use waveslice_render::Camera;
///
/// // 2 m above the origin, looking straight down with a 90° field of view.
/// let camera = Camera::look_at([0.0, 2.0, 0.0], [0.0, 0.0, 0.0], 90.0)?;
/// let centre = camera.ray_direction(50.0, 50.0, 100, 100);
/// assert!((centre[1] + 1.0).abs() < 1e-12);
/// # Ok::<(), waveslice_render::RenderError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    position: Vec3,
    /// Unit vector the camera looks along.
    forward: Vec3,
    /// Unit vector pointing to the right of the image.
    right: Vec3,
    /// Unit vector pointing to the top of the image.
    up: Vec3,
    /// `tan(vertical_fov / 2)`: the half-height of the image plane at unit distance.
    tan_half_fov: f64,
}

/// Where a world point lands in the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Continuous image column (pixel centres at `i + ½`).
    pub x: f64,
    /// Continuous image row, growing downwards.
    pub y: f64,
    /// Euclidean distance from the camera to the point, in metres.
    pub distance: f64,
    /// Image pixels per metre at the point's depth (for sizing sprites).
    pub pixels_per_metre: f64,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with world up +y.
    ///
    /// When looking straight up or down, +y cannot be the up hint; −z is used instead, so that
    /// a camera looking down sees x to the right and z growing down the image, like
    /// [`render_top_down`](super::render_top_down).
    ///
    /// # Errors
    /// [`RenderError::InvalidCamera`] if `eye == target`, a coordinate is not finite, or
    /// `vertical_fov_degrees` is not in (0, 180).
    pub fn look_at(eye: [f64; 3], target: [f64; 3], vertical_fov_degrees: f64) -> Result<Self, RenderError> {
        let forward = (Vec3::from_array(target) - Vec3::from_array(eye)).normalized();
        let up_hint = if forward.cross(Vec3::new(0.0, 1.0, 0.0)).length() < 1e-9 {
            [0.0, 0.0, -1.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        Self::look_at_with_up(eye, target, up_hint, vertical_fov_degrees)
    }

    /// A camera at `eye` looking at `target`; `up_hint` picks the roll (it need not be
    /// perpendicular to the view direction, only not parallel to it).
    ///
    /// # Errors
    /// [`RenderError::InvalidCamera`] if `eye == target`, `up_hint` is parallel to the view
    /// direction, a coordinate is not finite, or `vertical_fov_degrees` is not in (0, 180).
    pub fn look_at_with_up(
        eye: [f64; 3],
        target: [f64; 3],
        up_hint: [f64; 3],
        vertical_fov_degrees: f64,
    ) -> Result<Self, RenderError> {
        let invalid = |reason: String| Err(RenderError::InvalidCamera { reason });
        if !eye.iter().chain(&target).chain(&up_hint).all(|c| c.is_finite()) {
            return invalid(format!(
                "coordinates must be finite: eye {eye:?}, target {target:?}, up {up_hint:?}"
            ));
        }
        if !(vertical_fov_degrees > 0.0 && vertical_fov_degrees < 180.0) {
            return invalid(format!(
                "vertical field of view must be in (0°, 180°), got {vertical_fov_degrees}°"
            ));
        }
        let position = Vec3::from_array(eye);
        let view = Vec3::from_array(target) - position;
        // Finite inputs can still give an infinite difference (±f64::MAX): the length test
        // catches that as well as a zero view.
        if !(view.length() > 0.0 && view.length().is_finite()) {
            return invalid(format!("eye {eye:?} and target {target:?} coincide or are too far apart"));
        }
        let forward = view.normalized();
        let right = forward.cross(Vec3::from_array(up_hint));
        if !(right.length() > 1e-9 && right.length().is_finite()) {
            return invalid(format!("up hint {up_hint:?} is parallel to the view direction"));
        }
        let right = right.normalized();
        let up = right.cross(forward);
        Ok(Self {
            position,
            forward,
            right,
            up,
            tan_half_fov: (vertical_fov_degrees.to_radians() / 2.0).tan(),
        })
    }

    /// A view over the whole tank, framed for a 16:9 image: from the near long side
    /// (z < 0), 20° round towards x = 0, seeing the tank centre 16° below the horizontal, with
    /// a 40° vertical field of view. The pitch is then trimmed so that the tank's image is
    /// centred a little below the middle of the frame (leaving room for sky above a flat
    /// tank), and the camera placed as close as keeps the whole tank (floor to a quarter depth
    /// above the rest level) inside the middle 94 % of the frame.
    ///
    /// The renderer's default is [`Camera::paper_view`]; this one shows the tank as an object.
    ///
    /// # Errors
    /// [`RenderError::InvalidHeightField`] if the field does not pass
    /// [`HeightFieldView::validate`] (its bounds keep every camera distance finite).
    pub fn overview(field: &HeightFieldView) -> Result<Self, RenderError> {
        field.validate()?;
        let depth = (field.rest_level - field.floor).abs();
        let top = field.rest_level + 0.25 * depth;
        let corners: Vec<[f64; 3]> = [0.0, field.length_x]
            .into_iter()
            .flat_map(|x| [field.floor, top].map(|y| (x, y)))
            .flat_map(|(x, y)| [0.0, field.length_z].map(|z| [x, y, z]))
            .collect();
        let framing = Framing {
            elevation_degrees: 16.0,
            bearing_degrees: 200.0,
            vertical_fov_degrees: 40.0,
            middle: 0.58,
            margin: 0.03,
        };
        framing.frame(field, &corners)
    }

    /// The default view, framed like the paper's figures (SPEC §8): low over the water and
    /// close, from beyond the far (+x) corner on the z = `length_z` side, looking back towards
    /// the piston 40° off the tank's long axis. The waves, which travel along +x, come towards
    /// the camera obliquely, so their crests cross the frame as ridges, the nearest one large
    /// in the foreground; the low angle makes the Fresnel reflection of the sky and skyline
    /// strong enough to show every slope. 40° vertical field of view, framed for 16:9.
    ///
    /// The pitch puts the horizon 30 % down the frame (sky, clouds and skyline above it). The
    /// eye sits on the line rising at 12° from the centre of the still surface, as far back as
    /// keeps the water surface under the whole bottom edge of the frame (the near corner and
    /// side wall just out of view below), but never lower than one water depth above the rest
    /// level, so that crests stay below the eye. Only the tank's geometry places the camera,
    /// never the heights, so it holds still through an animation.
    ///
    /// ```
    /// use waveslice_render::{Camera, HeightFieldView};
    /// let heights = vec![0.16; 64 * 32];
    /// let field = HeightFieldView {
    ///     columns: 64, rows: 32, length_x: 1.6, length_z: 1.0,
    ///     heights: &heights, rest_level: 0.16, floor: 0.0, foam: None,
    /// };
    /// let camera = Camera::paper_view(&field)?;
    /// // Low: the eye is within a tank length of the water, but at least half a depth above it.
    /// let height = camera.position()[1] - 0.16;
    /// assert!(height >= 0.08 - 1e-9 && height < 1.6);
    /// # Ok::<(), waveslice_render::RenderError>(())
    /// ```
    ///
    /// # Errors
    /// [`RenderError::InvalidHeightField`] if the field does not pass
    /// [`HeightFieldView::validate`].
    pub fn paper_view(field: &HeightFieldView) -> Result<Self, RenderError> {
        field.validate()?;
        const ELEVATION_DEGREES: f64 = 12.0;
        const BEARING_DEGREES: f64 = 40.0;
        const VERTICAL_FOV_DEGREES: f64 = 40.0;
        /// Where the horizon sits, as a fraction of the frame height from the top.
        const HORIZON: f64 = 0.3;
        let rest = field.rest_level;
        let centre = Vec3::new(field.length_x / 2.0, rest, field.length_z / 2.0);
        let (elevation, bearing) = (ELEVATION_DEGREES.to_radians(), BEARING_DEGREES.to_radians());
        let towards_eye =
            Vec3::new(bearing.sin() * elevation.cos(), elevation.sin(), bearing.cos() * elevation.cos());
        let level_forward = Vec3::new(-towards_eye.x, 0.0, -towards_eye.z).normalized();
        // The horizon lies `focal · tan(pitch)` above the image centre.
        let pitch = ((0.5 - HORIZON) * 2.0 * (VERTICAL_FOV_DEGREES.to_radians() / 2.0).tan()).atan();
        let forward = level_forward * pitch.cos() + Vec3::new(0.0, -pitch.sin(), 0.0);
        let camera_at = |distance: f64| -> Result<Self, RenderError> {
            let eye = centre + towards_eye * distance;
            Self::look_at_with_up(
                eye.to_array(),
                (eye + forward).to_array(),
                [0.0, 1.0, 0.0],
                VERTICAL_FOV_DEGREES,
            )
        };
        let (width, height) = (1600, 900);
        // Whether the rays through the bottom edge's corners and middle meet the still surface
        // inside the tank. True as the distance goes to 0 (they point down from just above the
        // centre), false far away: bisect for the farthest distance where it holds.
        let water_under_bottom_edge = |camera: &Self| {
            [0.02, 0.5, 0.98].iter().all(|&across| {
                let d =
                    camera.ray_through(across * f64::from(width), 0.98 * f64::from(height), width, height);
                let drop = camera.position.y - rest;
                if d.y >= 0.0 {
                    return false;
                }
                let t = drop / -d.y;
                let (x, z) = (camera.position.x + t * d.x, camera.position.z + t * d.z);
                (0.0..=field.length_x).contains(&x) && (0.0..=field.length_z).contains(&z)
            })
        };
        let radius = 0.5 * field.length_x.hypot(field.length_z);
        let (mut near, mut far) = (0.0, 100.0 * radius);
        for _ in 0..48 {
            let middle = 0.5 * (near + far);
            if water_under_bottom_edge(&camera_at(middle)?) {
                near = middle;
            } else {
                far = middle;
            }
        }
        // Never lower than half a water depth above the rest level, and a whole depth when over
        // the water, so that ordinary crests stay below the eye.
        let camera = camera_at(near)?;
        let [x, y, z] = camera.position();
        let over_the_water = (0.0..=field.length_x).contains(&x) && (0.0..=field.length_z).contains(&z);
        let depth = (rest - field.floor).abs();
        let lowest = if over_the_water { depth } else { 0.5 * depth };
        if y - rest < lowest {
            return camera_at(lowest / elevation.sin());
        }
        Ok(camera)
    }

    /// The camera position, in metres.
    pub const fn position(&self) -> [f64; 3] {
        self.position.to_array()
    }

    /// The unit direction of the primary ray through image point (`pixel_x`, `pixel_y`) of a
    /// `width × height` image (see the module doc for the coordinate convention).
    pub fn ray_direction(&self, pixel_x: f64, pixel_y: f64, width: u32, height: u32) -> [f64; 3] {
        self.ray_through(pixel_x, pixel_y, width, height).to_array()
    }

    /// Where `point` lands in a `width × height` image, or `None` if it is not in front of the
    /// camera. The result may lie outside the image.
    pub fn project(&self, point: [f64; 3], width: u32, height: u32) -> Option<Projection> {
        let offset = Vec3::from_array(point) - self.position;
        let depth = offset.dot(self.forward);
        if depth <= 1e-9 {
            return None;
        }
        let focal = self.focal_length_pixels(height);
        Some(Projection {
            x: f64::from(width) / 2.0 + focal * offset.dot(self.right) / depth,
            y: f64::from(height) / 2.0 - focal * offset.dot(self.up) / depth,
            distance: offset.length(),
            pixels_per_metre: focal / depth,
        })
    }

    pub(crate) fn origin(&self) -> Vec3 {
        self.position
    }

    pub(crate) fn ray_through(&self, pixel_x: f64, pixel_y: f64, width: u32, height: u32) -> Vec3 {
        let focal = self.focal_length_pixels(height);
        let across = (pixel_x - f64::from(width) / 2.0) / focal;
        let upwards = (f64::from(height) / 2.0 - pixel_y) / focal;
        (self.forward + self.right * across + self.up * upwards).normalized()
    }

    /// The angle one pixel subtends near the image centre, radians, for an image `height`
    /// pixels tall.
    pub(crate) fn pixel_angle(&self, height: u32) -> f64 {
        1.0 / self.focal_length_pixels(height)
    }

    /// Distance of the image plane, in pixels, for an image `height` pixels tall.
    fn focal_length_pixels(&self, height: u32) -> f64 {
        f64::from(height) / 2.0 / self.tan_half_fov
    }
}

/// How [`Camera::overview`] places the camera: the direction it looks from, its lens, and
/// where the points it must show go in a 16:9 frame.
#[derive(Clone, Copy, Debug)]
struct Framing {
    /// Angle of the tank centre below the eye, degrees.
    elevation_degrees: f64,
    /// Compass direction from the tank centre to the eye, degrees: 0 is +z, 90 is +x.
    bearing_degrees: f64,
    vertical_fov_degrees: f64,
    /// Where the middle of the framed points' image should sit, as a fraction of the height.
    middle: f64,
    /// Fraction of the frame's width (and height) left clear at each side.
    margin: f64,
}

impl Framing {
    /// The closest camera that keeps `points` inside the frame, with the pitch trimmed so that
    /// their image is centred at `middle`.
    fn frame(&self, field: &HeightFieldView, points: &[[f64; 3]]) -> Result<Camera, RenderError> {
        let centre = Vec3::new(field.length_x / 2.0, field.rest_level, field.length_z / 2.0);
        let (elevation, bearing) = (self.elevation_degrees.to_radians(), self.bearing_degrees.to_radians());
        let towards_eye =
            Vec3::new(bearing.sin() * elevation.cos(), elevation.sin(), bearing.cos() * elevation.cos());
        let level_forward = Vec3::new(-towards_eye.x, 0.0, -towards_eye.z).normalized();
        let fov = self.vertical_fov_degrees;
        let (width, height) = (1600, 900);
        let camera_at = |pitch: f64, distance: f64| -> Result<Camera, RenderError> {
            let eye = centre + towards_eye * distance;
            let forward = level_forward * pitch.cos() + Vec3::new(0.0, -pitch.sin(), 0.0);
            Camera::look_at_with_up(eye.to_array(), (eye + forward).to_array(), [0.0, 1.0, 0.0], fov)
        };
        // The rows the points span, or `None` if one is behind the camera.
        let vertical_extent = |camera: &Camera| {
            points.iter().try_fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), &point| {
                let p = camera.project(point, width, height)?;
                Some((low.min(p.y), high.max(p.y)))
            })
        };
        let inside = self.margin..=1.0 - self.margin;
        let fits = |camera: &Camera| {
            points.iter().all(|&point| {
                camera.project(point, width, height).is_some_and(|p| {
                    inside.contains(&(p.x / f64::from(width))) && inside.contains(&(p.y / f64::from(height)))
                })
            })
        };
        // Fitting is monotone in the distance: bisect between "too close" and "fits".
        let depth = (field.rest_level - field.floor).abs();
        let radius = 0.5 * field.length_x.hypot(field.length_z).hypot(depth);
        let closest_fit = |pitch: f64| -> Result<Camera, RenderError> {
            let (mut near, mut far) = (0.0, 100.0 * radius);
            for _ in 0..48 {
                let middle = 0.5 * (near + far);
                if fits(&camera_at(pitch, middle)?) {
                    far = middle;
                } else {
                    near = middle;
                }
            }
            camera_at(pitch, far)
        };
        // Start a few degrees above the tank centre, then trim: each pass moves the points'
        // image middle to `middle` (an angle per image fraction of about the field of view)
        // and refits the distance. Three passes settle it to within a pixel or two.
        let mut pitch = elevation - 3.0_f64.to_radians();
        let mut camera = closest_fit(pitch)?;
        for _ in 0..3 {
            let Some((top_row, bottom_row)) = vertical_extent(&camera) else {
                break;
            };
            let middle = 0.5 * (top_row + bottom_row) / f64::from(height);
            pitch += (middle - self.middle) * fov.to_radians();
            camera = closest_fit(pitch)?;
        }
        Ok(camera)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_inverts_the_primary_ray() {
        let camera = Camera::look_at([0.3, 1.7, -2.0], [1.0, 0.2, 0.5], 50.0).expect("valid camera");
        for (x, y) in [(0.5, 0.5), (319.5, 17.25), (100.0, 359.0)] {
            let direction = Vec3::from_array(camera.ray_direction(x, y, 640, 360));
            let point = camera.origin() + direction * 3.25;
            let projected = camera.project(point.to_array(), 640, 360).unwrap();
            assert!((projected.x - x).abs() < 1e-9 && (projected.y - y).abs() < 1e-9);
            assert!((projected.distance - 3.25).abs() < 1e-9);
        }
    }

    #[test]
    fn looking_down_puts_x_right_and_z_down_the_image() {
        let camera = Camera::look_at([0.0, 1.0, 0.0], [0.0, 0.0, 0.0], 90.0).expect("valid camera");
        let right_of_centre = camera.project([0.5, 0.0, 0.0], 10, 10).unwrap();
        let below_centre = camera.project([0.0, 0.0, 0.5], 10, 10).unwrap();
        assert!((right_of_centre.x - 7.5).abs() < 1e-12 && (right_of_centre.y - 5.0).abs() < 1e-12);
        assert!((below_centre.x - 5.0).abs() < 1e-12 && (below_centre.y - 7.5).abs() < 1e-12);
    }

    /// The overview frames any tank shape: every corner of the water volume lands inside a
    /// 16:9 image, and the tank is not a speck (it spans at least half the width or height).
    #[test]
    fn the_overview_frames_long_square_and_wide_tanks() {
        for (length_x, length_z) in [(8.0, 0.5), (1.0, 1.0), (0.3, 2.0), (4.0, 2.0)] {
            let heights = [0.4; 4];
            let field = HeightFieldView {
                columns: 2,
                rows: 2,
                length_x,
                length_z,
                heights: &heights,
                rest_level: 0.4,
                floor: 0.0,
                foam: None,
            };
            let camera = Camera::overview(&field).expect("valid camera");
            let (width, height) = (640, 360);
            let (mut left, mut right, mut top, mut bottom) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for x in [0.0, length_x] {
                for y in [0.0, 0.4] {
                    for z in [0.0, length_z] {
                        let p = camera.project([x, y, z], width, height).unwrap();
                        assert!(
                            p.x > 0.0 && p.x < 640.0 && p.y > 0.0 && p.y < 360.0,
                            "{length_x}×{length_z}: {p:?}"
                        );
                        (left, right) = (left.min(p.x), right.max(p.x));
                        (top, bottom) = (top.min(p.y), bottom.max(p.y));
                    }
                }
            }
            assert!(
                right - left > 320.0 || bottom - top > 180.0,
                "{length_x}×{length_z}: too small: x {left}..{right}, y {top}..{bottom}"
            );
        }
    }

    /// The fraction of a `width × height` image whose pixel-centre rays meet the rest-level
    /// plane inside the tank's footprint or enter the tank through its side walls, measured by
    /// a slab test against the water box (independent of the renderer's march).
    fn water_coverage(camera: &Camera, field: &HeightFieldView, width: u32, height: u32) -> (f64, f64) {
        let origin = camera.origin();
        let (mut lower, mut all) = (0_u32, 0_u32);
        for y in 0..height {
            for x in 0..width {
                let d = camera.ray_through(f64::from(x) + 0.5, f64::from(y) + 0.5, width, height);
                let (mut enter, mut exit) = (0.0_f64, f64::INFINITY);
                let box_axes = [
                    (origin.x, d.x, field.length_x),
                    (origin.y - field.floor, d.y, field.rest_level - field.floor),
                    (origin.z, d.z, field.length_z),
                ];
                for (start, step, length) in box_axes {
                    if step.abs() < 1e-12 {
                        if start < 0.0 || start > length {
                            exit = -1.0;
                        }
                        continue;
                    }
                    let (a, b) = (-start / step, (length - start) / step);
                    enter = enter.max(a.min(b));
                    exit = exit.min(a.max(b));
                }
                if enter <= exit {
                    all += 1;
                    if y >= height / 3 {
                        lower += 1;
                    }
                }
            }
        }
        let pixels = f64::from(width * height);
        (f64::from(all) / pixels, f64::from(lower) / (pixels * 2.0 / 3.0))
    }

    /// The paper view frames every tank shape like the paper's figures: the horizon (sky) 30 %
    /// down the frame, the middle of the water's far edge in the frame, the water filling
    /// most of the lower two thirds (measured: 0.74 to 0.81 for every tank here; the ground
    /// between the tank and the horizon is the rest), and the eye low, but above the water by
    /// at least half its depth (a whole depth if it is over the water).
    #[test]
    fn the_paper_view_fills_the_lower_frame_with_water_for_any_tank() {
        let (rest, depth) = (0.16, 0.16);
        let tanks = [(1.6, 1.0, 0.7), (3.5, 1.0, 0.7), (1.0, 1.0, 0.7), (8.0, 0.5, 0.7), (0.3, 2.0, 0.7)];
        for (length_x, length_z, filled) in tanks {
            let heights = [rest; 4];
            let field = HeightFieldView {
                columns: 2,
                rows: 2,
                length_x,
                length_z,
                heights: &heights,
                rest_level: rest,
                floor: rest - depth,
                foam: None,
            };
            let camera = Camera::paper_view(&field).expect("valid camera");
            let tank = format!("{length_x}×{length_z}");
            let (width, height) = (160, 90);
            let [x, y, z] = camera.position();
            let over = (0.0..=length_x).contains(&x) && (0.0..=length_z).contains(&z);
            let above = y - rest;
            assert!(
                above >= 0.5 * depth - 1e-9
                    && (!over || above >= depth - 1e-9)
                    && above < length_x.max(length_z),
                "{tank}: the eye {:?} is too low or too high",
                camera.position()
            );
            let far_ahead = [x + 1e4 * camera.forward.x, y, z + 1e4 * camera.forward.z];
            let horizon = camera.project(far_ahead, width, height).expect("the horizon is ahead");
            assert!((horizon.y / f64::from(height) - 0.3).abs() < 1e-9, "{tank}: horizon at {horizon:?}");
            let far_middle = camera.project([length_x / 2.0, rest, 0.0], width, height).expect("ahead");
            assert!(
                (0.0..f64::from(width)).contains(&far_middle.x)
                    && (0.0..f64::from(height)).contains(&far_middle.y),
                "{tank}: the far edge's middle is out of frame at {far_middle:?}"
            );
            let (all, lower) = water_coverage(&camera, &field, width, height);
            assert!(lower > filled, "{tank}: water covers only {lower} of the lower frame ({all} of all)");
        }
    }

    #[test]
    fn points_behind_the_camera_do_not_project() {
        let camera = Camera::look_at([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 60.0).expect("valid camera");
        assert_eq!(camera.project([0.0, 0.0, -1.0], 8, 8), None);
    }
}
