//! Top-down frames of an episode: a small rasteriser drawing the episode's
//! geometry (walls, obstacles, slot, path, sensor beams, footprint) into an
//! RGB buffer. Presentation only: every position comes from the episode.

use crate::sim::Episode;
use crate::world::ConvexShape;

/// Smallest frame side, pixels.
pub const MIN_FRAME_PX: usize = 16;

/// Largest frame side, pixels.
pub const MAX_FRAME_PX: usize = 4096;

/// A frame size outside [`MIN_FRAME_PX`]`..=`[`MAX_FRAME_PX`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("frame size must be within {MIN_FRAME_PX}..={MAX_FRAME_PX} pixels, got {width} × {height}")]
pub struct FrameSizeError {
    /// Width asked for, pixels.
    pub width: usize,
    /// Height asked for, pixels.
    pub height: usize,
}

/// A frame of `ep` with its recorded path, `width × height` pixels; fails
/// on a size outside [`MIN_FRAME_PX`]`..=`[`MAX_FRAME_PX`].
pub fn episode_frame(ep: &Episode, width: usize, height: usize) -> Result<Canvas, FrameSizeError> {
    let sizes = MIN_FRAME_PX..=MAX_FRAME_PX;
    if !sizes.contains(&width) || !sizes.contains(&height) {
        return Err(FrameSizeError { width, height });
    }
    let path: Vec<[f64; 2]> = ep.trace.iter().map(|r| [r.x_m, r.y_m]).collect();
    Ok(frame(ep, &path, width, height))
}

/// An RGB colour.
pub type Rgb = [u8; 3];

const BACKGROUND: Rgb = [236, 236, 232];
const ROAD: Rgb = [188, 190, 194];
const SLOT: Rgb = [246, 226, 140];
const SLOT_EDGE: Rgb = [200, 160, 40];
const WALL: Rgb = [70, 70, 76];
const OBSTACLE: Rgb = [200, 70, 60];
const MOVING: Rgb = [220, 120, 40];
const PATH: Rgb = [40, 110, 200];
const BEAM_FAR: Rgb = [120, 190, 120];
const BEAM_NEAR: Rgb = [230, 60, 40];
const CAR: Rgb = [30, 80, 170];
const CAR_AVOIDING: Rgb = [150, 40, 150];
const CAR_FRONT: Rgb = [250, 250, 250];
const GOAL: Rgb = [30, 160, 60];

/// An RGB image, rows top to bottom.
#[derive(Debug, Clone)]
pub struct Canvas {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// `height × width × 3` bytes.
    pub pixels: Vec<u8>,
}

impl Canvas {
    /// A canvas filled with `colour`.
    pub fn new(width: usize, height: usize, colour: Rgb) -> Self {
        let mut pixels = Vec::with_capacity(width * height * 3);
        for _ in 0..width * height {
            pixels.extend_from_slice(&colour);
        }
        Canvas {
            width,
            height,
            pixels,
        }
    }

    #[inline]
    fn span(&mut self, y: usize, x0: usize, x1: usize, colour: Rgb) {
        let row = y * self.width * 3;
        for x in x0..x1 {
            let i = row + 3 * x;
            self.pixels[i..i + 3].copy_from_slice(&colour);
        }
    }

    /// Fills a polygon (pixel coordinates, any vertex order) by scanlines
    /// sampled at pixel centres, even-odd rule.
    pub fn fill_polygon(&mut self, points: &[[f64; 2]], colour: Rgb) {
        if points.len() < 3
            || points
                .iter()
                .any(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return;
        }
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        let y0 = (lo - 0.5).ceil().max(0.0) as usize;
        let y1 = ((hi - 0.5).floor() + 1.0).clamp(0.0, self.height as f64) as usize;
        let mut xs: Vec<f64> = Vec::with_capacity(8);
        for y in y0..y1 {
            let sy = y as f64 + 0.5;
            xs.clear();
            for i in 0..points.len() {
                let a = points[i];
                let b = points[(i + 1) % points.len()];
                if (a[1] <= sy) != (b[1] <= sy) {
                    xs.push(a[0] + (sy - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let x0 = (pair[0] - 0.5).ceil().clamp(0.0, self.width as f64) as usize;
                let x1 = ((pair[1] - 0.5).floor() + 1.0).clamp(0.0, self.width as f64) as usize;
                if x1 > x0 {
                    self.span(y, x0, x1, colour);
                }
            }
        }
    }

    /// Fills a disc (pixel coordinates).
    pub fn fill_circle(&mut self, center: [f64; 2], radius: f64, colour: Rgb) {
        if !(center[0].is_finite() && center[1].is_finite() && radius.is_finite()) {
            return;
        }
        let y0 = (center[1] - radius - 0.5).ceil().max(0.0) as usize;
        let y1 = ((center[1] + radius - 0.5).floor() + 1.0).clamp(0.0, self.height as f64) as usize;
        for y in y0..y1 {
            let dy = y as f64 + 0.5 - center[1];
            let half = (radius * radius - dy * dy).max(0.0).sqrt();
            let x0 = (center[0] - half - 0.5)
                .ceil()
                .clamp(0.0, self.width as f64) as usize;
            let x1 =
                ((center[0] + half - 0.5).floor() + 1.0).clamp(0.0, self.width as f64) as usize;
            if x1 > x0 {
                self.span(y, x0, x1, colour);
            }
        }
    }

    /// Draws a segment `width` pixels wide (pixel coordinates).
    pub fn line(&mut self, a: [f64; 2], b: [f64; 2], width: f64, colour: Rgb) {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        if !(len.is_finite() && len > 1e-9) {
            return;
        }
        let (nx, ny) = (-dy / len * 0.5 * width, dx / len * 0.5 * width);
        self.fill_polygon(
            &[
                [a[0] + nx, a[1] + ny],
                [b[0] + nx, b[1] + ny],
                [b[0] - nx, b[1] - ny],
                [a[0] - nx, a[1] - ny],
            ],
            colour,
        );
    }

    /// Draws the outline of a closed polygon.
    pub fn outline(&mut self, points: &[[f64; 2]], width: f64, colour: Rgb) {
        for i in 0..points.len() {
            self.line(points[i], points[(i + 1) % points.len()], width, colour);
        }
    }
}

/// Maps world metres to pixels: the whole world fits, y points up.
#[derive(Debug, Clone, Copy)]
struct View {
    scale: f64,
    x0: f64,
    y0: f64,
    height: f64,
}

impl View {
    #[inline]
    fn px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.x0 + p[0] * self.scale,
            self.height - (self.y0 + p[1] * self.scale),
        ]
    }

    fn all(&self, points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        points.iter().map(|p| self.px(*p)).collect()
    }
}

fn mix(a: Rgb, b: Rgb, t: f64) -> Rgb {
    let t = t.clamp(0.0, 1.0);
    [0, 1, 2].map(|i| (a[i] as f64 + (b[i] as f64 - a[i] as f64) * t).round() as u8)
}

/// A `width × height` frame of the episode. `path` holds earlier body-centre
/// positions (metres) to draw as the path so far.
pub fn frame(ep: &Episode, path: &[[f64; 2]], width: usize, height: usize) -> Canvas {
    let mut canvas = Canvas::new(width, height, BACKGROUND);
    let scenario = &ep.world.scenario;
    let (ww, wh) = (scenario.world.width_m, scenario.world.height_m);
    let scale = (width as f64 / ww).min(height as f64 / wh);
    let view = View {
        scale,
        x0: 0.5 * (width as f64 - ww * scale),
        y0: 0.5 * (height as f64 - wh * scale),
        height: height as f64,
    };
    let px_per_m = scale;

    // Road surface: from the slot's kerb to as far above the lane centre.
    let slot = &scenario.slot;
    let road_top = 2.0 * scenario.lane_y_m - slot.kerb_y_m;
    canvas.fill_polygon(
        &view.all(&[
            [0.0, slot.kerb_y_m],
            [ww, slot.kerb_y_m],
            [ww, road_top.min(wh)],
            [0.0, road_top.min(wh)],
        ]),
        ROAD,
    );
    let slot_rect = [
        [slot.x_min_m, slot.kerb_y_m],
        [slot.x_max_m, slot.kerb_y_m],
        [slot.x_max_m, slot.kerb_y_m + slot.depth_m],
        [slot.x_min_m, slot.kerb_y_m + slot.depth_m],
    ];
    canvas.fill_polygon(&view.all(&slot_rect), SLOT);
    canvas.outline(&view.all(&slot_rect), (0.06 * px_per_m).max(1.0), SLOT_EDGE);

    for body in ep.world.active() {
        let colour = match (body.obstacle, body.moving) {
            (None, _) => WALL,
            (Some(_), false) => OBSTACLE,
            (Some(_), true) => MOVING,
        };
        match &body.shape {
            ConvexShape::Polygon { vertices, .. } => {
                canvas.fill_polygon(&view.all(vertices), colour)
            }
            ConvexShape::Circle { center, radius } => {
                canvas.fill_circle(view.px(*center), radius * px_per_m, colour)
            }
        }
    }

    let goal = ep.planner.parking.goal;
    canvas.fill_circle(
        view.px([goal.center_x, goal.center_y]),
        (0.12 * px_per_m).max(2.0),
        GOAL,
    );

    let path_width = (0.05 * px_per_m).max(1.0);
    for w in path.windows(2) {
        canvas.line(view.px(w[0]), view.px(w[1]), path_width, PATH);
    }

    // Sensor beams from their mounts along their axes, as long as the
    // reading; near readings redder.
    let c = ep.center();
    let (s, co) = ep.pose.heading.sin_cos();
    let hl = 0.5 * ep.vehicle.length_m;
    let sensors = ep.sensors();
    let max_range = sensors.config.max_range_m;
    let origins = sensors.mount_origins(c, (s, co));
    for ((mount, origin), reading) in sensors.config.layout.iter().zip(origins).zip(ep.readings) {
        let dir = ep.pose.heading + mount.angle_rad;
        let tip = [
            origin[0] + reading * dir.cos(),
            origin[1] + reading * dir.sin(),
        ];
        let colour = mix(BEAM_NEAR, BEAM_FAR, reading / max_range.max(1e-9));
        canvas.line(
            view.px(origin),
            view.px(tip),
            (0.03 * px_per_m).max(1.0),
            colour,
        );
    }

    let corners = ep.corners();
    let body_colour = if ep.mode == crate::control::Mode::Avoiding {
        CAR_AVOIDING
    } else {
        CAR
    };
    canvas.fill_polygon(&view.all(&corners), body_colour);
    // The front: corners 0 and 3 are front-left and front-right.
    let nose = [
        corners[0],
        corners[3],
        [c[0] + 0.6 * hl * co, c[1] + 0.6 * hl * s],
    ];
    canvas.fill_polygon(&view.all(&nose), CAR_FRONT);
    canvas
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fills_cover_their_area() {
        let mut c = Canvas::new(20, 10, [0, 0, 0]);
        c.fill_polygon(
            &[[2.0, 2.0], [12.0, 2.0], [12.0, 7.0], [2.0, 7.0]],
            [255, 0, 0],
        );
        let red = c.pixels.chunks(3).filter(|p| p[0] == 255).count();
        assert_eq!(red, 50);
        let mut d = Canvas::new(20, 20, [0, 0, 0]);
        d.fill_circle([10.0, 10.0], 5.0, [0, 255, 0]);
        let green = d.pixels.chunks(3).filter(|p| p[1] == 255).count() as f64;
        assert!((green - std::f64::consts::PI * 25.0).abs() < 8.0, "{green}");
        // Off-canvas and degenerate input draws nothing and does not panic.
        d.fill_polygon(&[[-50.0, -50.0], [-40.0, -50.0], [-40.0, -40.0]], [9, 9, 9]);
        d.line([f64::NAN, 0.0], [1.0, 1.0], 2.0, [9, 9, 9]);
        assert!(!d.pixels.chunks(3).any(|p| p[0] == 9));
    }

    #[test]
    fn frames_of_a_bad_size_are_refused() {
        let ep = crate::sim::Episode::new(
            std::sync::Arc::new(crate::world::load("paper-static").unwrap()),
            crate::vehicle::preset("i20").unwrap(),
            Default::default(),
            0,
        )
        .unwrap();
        let frame = episode_frame(&ep, 64, 48).unwrap();
        assert_eq!(frame.pixels.len(), 64 * 48 * 3);
        assert!(episode_frame(&ep, 8, 48).is_err());
        assert!(episode_frame(&ep, 64, MAX_FRAME_PX + 1).is_err());
    }
}
