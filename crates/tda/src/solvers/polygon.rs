//! Convex polygons in the 2-D nullspace of an n + 2 cable robot, as intersections of
//! half-planes `aᵀλ ≤ b`, with each edge labelled by the constraint that made it.

/// A half-plane `a · λ ≤ b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// Outward normal (not necessarily unit).
    pub a: [f64; 2],
    /// Offset.
    pub b: f64,
}

/// A convex polygon, vertices counter-clockwise; edge k runs from vertex k to vertex k + 1 and
/// lies on constraint `labels[k]` (`None` for the initial bounding box).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Polygon {
    /// Vertices.
    pub vertices: Vec<[f64; 2]>,
    /// Which constraint each edge lies on.
    pub labels: Vec<Option<usize>>,
}

impl Polygon {
    /// The square `|λ₁|, |λ₂| ≤ half_width` centred on `center`.
    pub fn square(center: [f64; 2], half_width: f64) -> Polygon {
        let [cx, cy] = center;
        let h = half_width;
        Polygon {
            vertices: vec![
                [cx - h, cy - h],
                [cx + h, cy - h],
                [cx + h, cy + h],
                [cx - h, cy + h],
            ],
            labels: vec![None; 4],
        }
    }

    /// Whether nothing is left.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Clips by `plane`, labelling the new edge with `label` (Sutherland–Hodgman, one plane).
    pub fn clip(&mut self, plane: &HalfPlane, label: usize) {
        let k = self.vertices.len();
        if k == 0 {
            return;
        }
        let value = |v: &[f64; 2]| plane.a[0] * v[0] + plane.a[1] * v[1] - plane.b;
        let vals: Vec<f64> = self.vertices.iter().map(value).collect();
        if vals.iter().all(|&v| v <= 0.0) {
            return;
        }
        let mut vertices = Vec::with_capacity(k + 1);
        let mut labels = Vec::with_capacity(k + 1);
        for i in 0..k {
            let j = (i + 1) % k;
            let (p, q) = (self.vertices[i], self.vertices[j]);
            let (vp, vq) = (vals[i], vals[j]);
            if vp <= 0.0 {
                vertices.push(p);
                if vq > 0.0 && vp == 0.0 {
                    // p lies on the cut: the polygon leaves it along the new edge.
                    labels.push(Some(label));
                } else {
                    labels.push(self.labels[i]);
                    if vq > 0.0 {
                        vertices.push(lerp(p, q, vp / (vp - vq)));
                        labels.push(Some(label));
                    }
                }
            } else if vq < 0.0 {
                vertices.push(lerp(p, q, vp / (vp - vq)));
                labels.push(self.labels[i]);
            }
        }
        self.vertices = vertices;
        self.labels = labels;
    }

    /// Area-weighted centroid (the barycenter of the region), `None` for a degenerate polygon.
    pub fn centroid(&self) -> Option<[f64; 2]> {
        let k = self.vertices.len();
        if k < 3 {
            return None;
        }
        let o = self.vertices[0];
        let (mut area, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for i in 1..k - 1 {
            let p = [self.vertices[i][0] - o[0], self.vertices[i][1] - o[1]];
            let q = [
                self.vertices[i + 1][0] - o[0],
                self.vertices[i + 1][1] - o[1],
            ];
            let cross = p[0] * q[1] - p[1] * q[0];
            area += cross;
            cx += cross * (p[0] + q[0]);
            cy += cross * (p[1] + q[1]);
        }
        if area.abs() < 1e-300 {
            return None;
        }
        Some([o[0] + cx / (3.0 * area), o[1] + cy / (3.0 * area)])
    }
}

fn lerp(p: [f64; 2], q: [f64; 2], t: f64) -> [f64; 2] {
    [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_square_by_a_diagonal_leaves_a_labelled_triangle() {
        let mut poly = Polygon::square([0.0, 0.0], 1.0);
        poly.clip(
            &HalfPlane {
                a: [1.0, 1.0],
                b: 0.0,
            },
            7,
        );
        assert_eq!(poly.vertices.len(), 3);
        assert_eq!(poly.labels.iter().filter(|l| **l == Some(7)).count(), 1);
        let c = poly.centroid().unwrap();
        assert!((c[0] + 1.0 / 3.0).abs() < 1e-12 && (c[1] + 1.0 / 3.0).abs() < 1e-12);
        poly.clip(
            &HalfPlane {
                a: [-1.0, -1.0],
                b: -0.5,
            },
            8,
        );
        assert!(poly.is_empty());
    }
}
