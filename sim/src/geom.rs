//! Tiny 2-D vector helpers on `[f32; 2]` (world units), shared by the flock,
//! the cameras and the pictures.

/// A point or vector in world units.
pub type V2 = [f32; 2];

pub fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}
pub fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
pub fn scale(a: V2, s: f32) -> V2 {
    [a[0] * s, a[1] * s]
}
pub fn dot(a: V2, b: V2) -> f32 {
    a[0] * b[0] + a[1] * b[1]
}
pub fn len(a: V2) -> f32 {
    dot(a, a).sqrt()
}
pub fn dist(a: V2, b: V2) -> f32 {
    len(sub(a, b))
}
pub fn dist2(a: V2, b: V2) -> f32 {
    let d = sub(a, b);
    dot(d, d)
}
/// `a` scaled to length at most `m`.
pub fn clamp_len(a: V2, m: f32) -> V2 {
    let l = len(a);
    if l > m && l > 0.0 { scale(a, m / l) } else { a }
}
/// Unit vector along `a`, or zero for a (near-)zero vector.
pub fn unit(a: V2) -> V2 {
    let l = len(a);
    if l > 1e-9 {
        scale(a, 1.0 / l)
    } else {
        [0.0, 0.0]
    }
}
/// Mean of points; `None` when empty.
pub fn centroid(ps: impl IntoIterator<Item = V2>) -> Option<V2> {
    let (mut s, mut n) = ([0.0f64; 2], 0u32);
    for p in ps {
        s[0] += p[0] as f64;
        s[1] += p[1] as f64;
        n += 1;
    }
    (n > 0).then(|| [(s[0] / n as f64) as f32, (s[1] / n as f64) as f32])
}
/// Heading (rad) of the direction from `a` to `b`.
pub fn heading_to(a: V2, b: V2) -> f32 {
    (b[1] - a[1]).atan2(b[0] - a[0])
}
/// Angle difference wrapped to `(-π, π]`.
pub fn wrap_angle(a: f32) -> f32 {
    let t = core::f32::consts::TAU;
    let mut x = a % t;
    if x > core::f32::consts::PI {
        x -= t;
    } else if x <= -core::f32::consts::PI {
        x += t;
    }
    x
}
