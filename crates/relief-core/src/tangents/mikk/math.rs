//! The library's vector arithmetic, operation for operation: the same products, sums and
//! square roots in the same order, so that every result has the same bits.

/// A vector as the library holds it.
pub(super) type V3 = [f32; 3];

/// `fabsf(x) > f32::MIN_POSITIVE`, the library's test for a usable magnitude.
pub(super) fn not_zero(x: f32) -> bool {
    let a = if x.is_sign_negative() { -x } else { x };
    a > f32::MIN_POSITIVE
}

/// `|x|` as the library takes it (a sign test, not a bit mask).
pub(super) fn fabsf(x: f32) -> f32 {
    if x.is_sign_negative() { -x } else { x }
}

pub(super) fn dot(a: V3, b: V3) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(super) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `k * v`, each component `k * v[i]`.
pub(super) fn scale(k: f32, v: V3) -> V3 {
    [k * v[0], k * v[1], k * v[2]]
}

pub(super) fn length(v: V3) -> f32 {
    dot(v, v).sqrt()
}

/// `v / |v|` as `v · (1 / |v|)`, or `v` unchanged when every component is (nearly) zero.
pub(super) fn normalized_or_zero(v: V3) -> V3 {
    if not_zero(v[0]) || not_zero(v[1]) || not_zero(v[2]) {
        scale(length(v).recip(), v)
    } else {
        v
    }
}

/// `v` projected onto the plane of the unit normal `n`, normalised: `v − (n·v)·n`.
pub(super) fn project(v: V3, n: V3) -> V3 {
    normalized_or_zero(sub(v, scale(dot(n, v), n)))
}

/// The library's arc cosine, taken in double precision.
pub(super) fn acos(x: f32) -> f32 {
    f64::from(x).acos() as f32
}
