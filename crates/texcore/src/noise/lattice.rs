//! Shared pieces of the lattice bases (gradient, value and wave noise): the
//! quintic fade and multilinear interpolation that carries its gradient.

/// Perlin's quintic fade 6t^5 - 15t^4 + 10t^3 and its derivative
/// 30t^2(t - 1)^2. Its second derivative vanishes at 0 and 1, so the noise is
/// C2 and bump-mapped surfaces show no creases along lattice planes.
#[inline(always)]
pub(crate) fn quintic(t: f32) -> (f32, f32) {
    let t2 = t * t;
    let fade = t2 * t * (t * (t * 6.0 - 15.0) + 10.0);
    // 30 (t(t - 1))², with t(t - 1) as t² - t: the square is at hand.
    let s = t2 - t;
    (fade, 30.0 * s * s)
}

/// A value with its gradient in N dimensions.
#[derive(Clone, Copy)]
pub(crate) struct Dual<const N: usize> {
    pub value: f32,
    pub grad: [f32; N],
}

impl<const N: usize> Dual<N> {
    #[inline(always)]
    pub(crate) fn new(value: f32, grad: [f32; N]) -> Self {
        Self { value, grad }
    }
}

/// Interpolates `a` to `b` by the fade `t` of coordinate `axis` (whose
/// derivative is `dt`): value a + t(b - a); gradient by the product rule.
/// When `G` is false the gradient arithmetic is dead and compiles away.
#[inline(always)]
pub(crate) fn lerp<const N: usize, const G: bool>(a: Dual<N>, b: Dual<N>, t: f32, dt: f32, axis: usize) -> Dual<N> {
    let diff = b.value - a.value;
    let value = a.value + t * diff;
    let mut grad = [0.0; N];
    if G {
        for k in 0..N {
            grad[k] = a.grad[k] + t * (b.grad[k] - a.grad[k]);
        }
        grad[axis] += dt * diff;
    }
    Dual { value, grad }
}

/// A lattice cell in 3D: the corner coordinates already multiplied by the
/// hash primes, and the point's offset inside the cell.
#[derive(Clone, Copy)]
pub(crate) struct Cell3 {
    pub hashed: [[i32; 2]; 3],
    pub frac: [f32; 3],
}

impl Cell3 {
    #[inline(always)]
    pub(crate) fn locate(x: f32, y: f32, z: f32) -> Self {
        use crate::hash::{PRIME_X, PRIME_Y, PRIME_Z, floor_to_int};
        let (xi, yi, zi) = (floor_to_int(x), floor_to_int(y), floor_to_int(z));
        let axis = |i: i32, prime: i32| {
            let base = i.wrapping_mul(prime);
            [base, base.wrapping_add(prime)]
        };
        Self {
            hashed: [axis(xi, PRIME_X), axis(yi, PRIME_Y), axis(zi, PRIME_Z)],
            frac: [x - xi as f32, y - yi as f32, z - zi as f32],
        }
    }

    /// Blends `corner(hashed corner, offset from corner)` over the eight
    /// corners with the fades `fade(frac)`. Written out corner by corner (its
    /// short loops have constant bounds and unroll, so no array is indexed
    /// at run time) so the whole cell stays in registers and the loop over
    /// points vectorizes.
    ///
    /// The value is three levels of [`lerp`] (x, then y, then z). With `G`
    /// the gradient is summed in the form the AVX-512 gradient kernel
    /// computes fastest, so both give the same bits: the corners' own
    /// gradients weighted by their trilinear weights, in corner order (x
    /// fastest), plus each fade's slope times the differences along its
    /// axis, blended over the other two. Gradient noise's corner gradients
    /// are 0 or ±1, so there every weighted gradient is exact and the
    /// kernel may fuse its multiply-adds. The slopes' terms stay unfused:
    /// fused on every path they spilled AVX2's sixteen registers and made
    /// its gradients 15% slower.
    #[inline(always)]
    pub(crate) fn blend<const G: bool>(
        &self,
        fade: impl Fn(f32) -> (f32, f32),
        corner: impl Fn(i32, [f32; 3]) -> Dual<3>,
    ) -> Dual<3> {
        let [hx, hy, hz] = self.hashed;
        let [fx, fy, fz] = self.frac;
        let c = |dx: usize, dy: usize, dz: usize| {
            corner(hx[dx] ^ hy[dy] ^ hz[dz], [fx - dx as f32, fy - dy as f32, fz - dz as f32])
        };
        let (u, du) = fade(fx);
        let (v, dv) = fade(fy);
        let (w, dw) = fade(fz);
        let lerp = |a: f32, b: f32, t: f32| {
            let diff = b - a;
            (a + t * diff, diff)
        };
        // The x edges in order: (y, z) = (0, 0), (1, 0), (0, 1), (1, 1).
        let edges =
            [(c(0, 0, 0), c(1, 0, 0)), (c(0, 1, 0), c(1, 1, 0)), (c(0, 0, 1), c(1, 0, 1)), (c(0, 1, 1), c(1, 1, 1))];
        let (x00, dx00) = lerp(edges[0].0.value, edges[0].1.value, u);
        let (x10, dx10) = lerp(edges[1].0.value, edges[1].1.value, u);
        let (x01, dx01) = lerp(edges[2].0.value, edges[2].1.value, u);
        let (x11, dx11) = lerp(edges[3].0.value, edges[3].1.value, u);
        let (y0, dy0) = lerp(x00, x10, v);
        let (y1, dy1) = lerp(x01, x11, v);
        let (value, dz) = lerp(y0, y1, w);
        if !G {
            return Dual { value, grad: [0.0; 3] };
        }
        let (iu, iv, iw) = (1.0 - u, 1.0 - v, 1.0 - w);
        let yz = [iv * iw, v * iw, iv * w, v * w];
        let mut gsum = [0.0f32; 3];
        for (e, (a, b)) in edges.iter().enumerate() {
            let (wa, wb) = (iu * yz[e], u * yz[e]);
            for k in 0..3 {
                let first = if e == 0 { wa * a.grad[k] } else { gsum[k] + wa * a.grad[k] };
                gsum[k] = first + wb * b.grad[k];
            }
        }
        let sx = (yz[0] * dx00 + yz[1] * dx10) + (yz[2] * dx01 + yz[3] * dx11);
        let sy = iw * dy0 + w * dy1;
        Dual { value, grad: [gsum[0] + du * sx, gsum[1] + dv * sy, gsum[2] + dw * dz] }
    }
}

/// A lattice cell in 4D (see [`Cell3`]).
#[derive(Clone, Copy)]
pub(crate) struct Cell4 {
    pub hashed: [[i32; 2]; 4],
    pub frac: [f32; 4],
}

impl Cell4 {
    #[inline(always)]
    pub(crate) fn locate(p: [f32; 4]) -> Self {
        use crate::hash::{PRIME_W, PRIME_X, PRIME_Y, PRIME_Z, floor_to_int};
        let primes = [PRIME_X, PRIME_Y, PRIME_Z, PRIME_W];
        let i = p.map(floor_to_int);
        Self {
            hashed: std::array::from_fn(|a| {
                let base = i[a].wrapping_mul(primes[a]);
                [base, base.wrapping_add(primes[a])]
            }),
            frac: std::array::from_fn(|a| p[a] - i[a] as f32),
        }
    }

    /// Blends `corner(hashed corner, offset)` over the sixteen corners with
    /// the quintic fade, written out as two cubes along w.
    #[inline(always)]
    pub(crate) fn blend<const G: bool>(&self, corner: impl Fn(i32, [f32; 4]) -> Dual<4>) -> Dual<4> {
        let fades = self.frac.map(quintic);
        let (q, dq) = fades[3];
        lerp::<4, G>(self.cube::<G>(&corner, 0, fades), self.cube::<G>(&corner, 1, fades), q, dq, 3)
    }

    /// The trilinear blend of the cube at w offset `dw_i`. A method marked
    /// `inline(always)` rather than a closure: as a closure called twice,
    /// LLVM kept it out of line, and the batch loops stopped vectorizing.
    #[inline(always)]
    fn cube<const G: bool>(
        &self,
        corner: &impl Fn(i32, [f32; 4]) -> Dual<4>,
        dw_i: usize,
        fades: [(f32, f32); 4],
    ) -> Dual<4> {
        let [(u, du), (v, dv), (w, dw), _] = fades;
        let c = |dx: usize, dy: usize, dz: usize| self.corner::<G>(corner, [dx, dy, dz, dw_i]);
        let x00 = lerp::<4, G>(c(0, 0, 0), c(1, 0, 0), u, du, 0);
        let x10 = lerp::<4, G>(c(0, 1, 0), c(1, 1, 0), u, du, 0);
        let x01 = lerp::<4, G>(c(0, 0, 1), c(1, 0, 1), u, du, 0);
        let x11 = lerp::<4, G>(c(0, 1, 1), c(1, 1, 1), u, du, 0);
        let y0 = lerp::<4, G>(x00, x10, v, dv, 1);
        let y1 = lerp::<4, G>(x01, x11, v, dv, 1);
        lerp::<4, G>(y0, y1, w, dw, 2)
    }

    /// `corner` at the cell corner offset by `d` (each 0 or 1).
    #[inline(always)]
    fn corner<const G: bool>(&self, corner: &impl Fn(i32, [f32; 4]) -> Dual<4>, d: [usize; 4]) -> Dual<4> {
        let [hx, hy, hz, hw] = self.hashed;
        let [fx, fy, fz, fw] = self.frac;
        corner(
            hx[d[0]] ^ hy[d[1]] ^ hz[d[2]] ^ hw[d[3]],
            [fx - d[0] as f32, fy - d[1] as f32, fz - d[2] as f32, fw - d[3] as f32],
        )
    }
}

/// Flips the sign of `x` when bit `bit` of `h` is set (branch-free).
#[inline(always)]
pub(crate) fn flip_if(h: i32, bit: u32, x: f32) -> f32 {
    f32::from_bits(x.to_bits() ^ ((((h >> bit) & 1) as u32) << 31))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_knots() {
        assert_eq!(quintic(0.0), (0.0, 0.0));
        let (f1, d1) = quintic(1.0);
        assert!((f1 - 1.0).abs() < 1e-6 && d1.abs() < 1e-6);
        let (fh, _) = quintic(0.5);
        assert!((fh - 0.5).abs() < 1e-6);
        // derivative against a central difference
        for i in 1..20 {
            let t = i as f32 / 20.0;
            let h = 1e-3;
            let fd = (quintic(t + h).0 - quintic(t - h).0) / (2.0 * h);
            assert!((fd - quintic(t).1).abs() < 1e-3, "t = {t}");
        }
    }

    #[test]
    fn flip_if_flips_sign() {
        assert_eq!(flip_if(0b10, 1, 2.0), -2.0);
        assert_eq!(flip_if(0b01, 1, 2.0), 2.0);
    }
}
