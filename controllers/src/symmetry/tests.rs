//! Tests of §K.1–K.4 and the §K.7 ProMP action: subgroup lists against brute force, the group laws,
//! the projection's properties (idempotent, orthogonal, invariant, equivariant, image = fixed points,
//! dim Fix), the middle points' spectrum, and φ_{K₁} against the §H.2–H.3 symmetrisation.

use super::*;
use crate::numerics::Rng;
use crate::promp::{Basis, Surface, SymmetrisationMethod, SymmetriseOptions, Symmetriser};
use nalgebra::{DMatrix, Matrix3, Vector3};

fn dih(n: usize) -> Dihedral {
    Dihedral::new(n).unwrap()
}

fn random(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.normal()).collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Linear part of an affine map: columns `f(e_i) − f(0)`.
fn linear(dim: usize, f: impl Fn(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let zero = f(&vec![0.0; dim]);
    let mut m = DMatrix::zeros(dim, dim);
    for i in 0..dim {
        let mut e = vec![0.0; dim];
        e[i] = 1.0;
        let col = f(&e);
        for r in 0..dim {
            m[(r, i)] = col[r] - zero[r];
        }
    }
    m
}

/// Orthogonal projector onto `{x : A_g x = x ∀ g}` (null space of the stacked A_g − I, by SVD).
fn fixed_point_projector(mats: &[DMatrix<f64>]) -> DMatrix<f64> {
    let dim = mats[0].nrows();
    let mut stacked = DMatrix::zeros(dim * mats.len(), dim);
    for (k, a) in mats.iter().enumerate() {
        stacked.view_mut((k * dim, 0), (dim, dim)).copy_from(&(a - DMatrix::identity(dim, dim)));
    }
    let svd = (stacked.transpose() * &stacked).symmetric_eigen();
    let mut p = DMatrix::zeros(dim, dim);
    for (i, &v) in svd.eigenvalues.iter().enumerate() {
        if v.abs() < 1e-9 {
            let u = svd.eigenvectors.column(i);
            p += u * u.transpose();
        }
    }
    p
}

fn planar_vectors(n: usize, layers: usize) -> Action {
    Action::new(dih(n), &[Attribute::Vector(layers)], RigFrame::new(Vector3::zeros(), Matrix3::identity()).unwrap())
        .unwrap()
}

/// The §K.8 design vector of one arm: base offset and heading (vectors), height and pitch (scalars),
/// roll (pseudo-scalar).
fn design() -> Action {
    let attrs = [Attribute::Vector(2), Attribute::Scalar(2), Attribute::PseudoScalar(1)];
    Action::new(dih(2), &attrs, RigFrame::new(Vector3::zeros(), Matrix3::identity()).unwrap()).unwrap()
}

/// Two arms' ProMP weights (M per coordinate) about a tilted, shifted plane (the rig frame of §K.7).
fn promp_action(m: usize, plane: &Surface) -> Action {
    let frame = RigFrame::from_plane(plane, Vector3::new(0.1, 0.0, 0.3)).unwrap();
    Action::new(dih(2), &[Attribute::Point(m)], frame).unwrap()
}

fn tilted_plane() -> Surface {
    Surface::plane(Vector3::new(0.05, 1.0, 0.17), -0.04).unwrap()
}

fn name_list(n: usize) -> Vec<String> {
    subgroups(&dih(n)).iter().map(Subgroup::name).collect()
}

#[test]
fn subgroup_lists_have_tau_plus_sigma_members_and_equal_the_brute_force_closure() {
    for (n, want) in [(2, 5), (3, 6), (4, 10), (6, 16)] {
        let g = dih(n);
        let subs = subgroups(&g);
        assert_eq!(subs.len(), want, "Dih{n}: {:?}", name_list(n));
        // Brute force: every subset of the 2n elements that contains e and is closed under composition.
        let all = g.elements();
        let mut brute: Vec<Vec<Element>> = Vec::new();
        for mask in 0u32..(1 << all.len()) {
            let set: Vec<Element> = (0..all.len()).filter(|i| mask >> i & 1 == 1).map(|i| all[i]).collect();
            let closed = set.iter().all(|&a| set.iter().all(|&b| set.contains(&g.compose(a, b))));
            if set.contains(&Element::IDENTITY) && closed {
                let mut s = set;
                s.sort();
                brute.push(s);
            }
        }
        let mut listed: Vec<Vec<Element>> = subs.iter().map(|s| s.elements.clone()).collect();
        listed.sort();
        brute.sort();
        assert_eq!(listed, brute, "Dih{n}");
        for s in &subs {
            assert_eq!(closure(&g, &s.elements), s.elements, "{} is closed", s.name());
        }
    }
}

#[test]
fn dih4_and_dih2_subgroups_and_neighbours_are_those_of_section_k2() {
    let g4 = dih(4);
    let elems = |name: &str| by_name(&g4, name).unwrap().elements;
    let (r, s) = (Element::rotation, Element::reflection);
    let sorted = |mut v: Vec<Element>| {
        v.sort();
        v
    };
    assert_eq!(elems("H4"), vec![Element::IDENTITY]);
    assert_eq!(elems("H2"), sorted(vec![r(0), r(2)]));
    assert_eq!(elems("H1"), sorted(vec![r(0), r(1), r(2), r(3)]));
    assert_eq!(elems("K3"), sorted(vec![r(0), s(3)]));
    assert_eq!(elems("H2,0"), sorted(vec![r(0), r(2), s(0), s(2)]));
    assert_eq!(elems("H2,1"), sorted(vec![r(0), r(2), s(1), s(3)]));
    assert_eq!(elems("H1,0"), g4.elements().into_iter().collect::<Vec<_>>().tap_sort());
    let all = subgroups(&g4);
    let idx = |name: &str| all.iter().position(|s| s.name() == name).unwrap();
    let nb: Vec<String> = neighbours(&all, idx("K0")).iter().map(|&i| all[i].name()).collect();
    assert_eq!(nb, ["K0", "H4", "H2,0"]);

    let g2 = dih(2);
    let all = subgroups(&g2);
    assert_eq!(name_list(2), ["H2", "H1", "K0", "K1", "H1,0"]);
    let names = |i: usize| neighbours(&all, i).iter().map(|&j| all[j].name()).collect::<Vec<_>>();
    assert_eq!(names(0), ["H2", "H1", "K0", "K1"]);
    for i in 1..4 {
        assert_eq!(names(i), [all[i].name(), "H2".into(), "H1,0".into()]);
    }
    assert_eq!(names(4), ["H1,0", "H1", "K0", "K1"]);
    assert!(by_name(&g2, "H3").unwrap_err().to_string().contains("'H3' is not a subgroup of Dih2"));
    assert!(Dihedral::new(1).unwrap_err().to_string().contains("n = 1"));
}

trait TapSort {
    fn tap_sort(self) -> Self;
}
impl TapSort for Vec<Element> {
    fn tap_sort(mut self) -> Self {
        self.sort();
        self
    }
}

#[test]
fn matrices_slots_and_the_action_are_homomorphisms() {
    let mut rng = Rng::new(3);
    for n in [2, 3, 4, 6] {
        let g = dih(n);
        let act = planar_vectors(n, 2);
        let theta = random(&mut rng, act.dim());
        let mut worst: f64 = 0.0;
        for a in g.elements() {
            for b in g.elements() {
                let ab = g.compose(a, b);
                worst = worst.max((g.matrix(a) * g.matrix(b) - g.matrix(ab)).abs().max());
                for j in 0..n {
                    assert_eq!(g.slot(a, g.slot(b, j)), g.slot(ab, j));
                }
                let left = act.apply(a, &act.apply(b, &theta).unwrap()).unwrap();
                worst = worst.max(max_diff(&left, &act.apply(ab, &theta).unwrap()));
            }
            assert_eq!(g.compose(a, g.inverse(a)), Element::IDENTITY);
        }
        // Measured 4.4e-16 (n = 6).
        assert!(worst < 2e-15, "Dih{n}: homomorphism error {worst:e}");
    }
    // Dih₄: s₀ swaps slots 1 and 3 (v₂ ↔ v₄ of the seed).
    let g4 = dih(4);
    assert_eq!((0..4).map(|j| g4.slot(Element::reflection(0), j)).collect::<Vec<_>>(), [0, 3, 2, 1]);
}

/// Every property of §K.3 for every subgroup of one action (tolerances: measured ≤ 4e-16).
fn check_projections(act: &Action, dims: &[usize]) {
    let g = act.group();
    let all = subgroups(g);
    let dim = act.dim();
    let mut rng = Rng::new(11);
    let theta = random(&mut rng, dim);
    for (sub, &want) in all.iter().zip(dims) {
        let p = Projection::new(act, sub).unwrap();
        let phi = p.apply(&theta).unwrap();
        let tag = sub.name();
        assert!(max_diff(&p.apply(&phi).unwrap(), &phi) < 1e-14, "{tag}: idempotent");
        let lin = linear(dim, |x| p.apply(x).unwrap());
        assert!((&lin - lin.transpose()).abs().max() < 1e-14, "{tag}: orthogonal");
        for &h in &sub.elements {
            assert!(max_diff(&act.apply(h, &phi).unwrap(), &phi) < 1e-14, "{tag}: image is symmetric");
            assert!(max_diff(&p.apply(&act.apply(h, &theta).unwrap()).unwrap(), &phi) < 1e-14, "{tag}: invariant");
        }
        for h in g.elements() {
            let conj = Projection::new(act, conjugate(g, &all, sub, h).unwrap()).unwrap();
            let lhs = conj.apply(&act.apply(h, &theta).unwrap()).unwrap();
            assert!(max_diff(&lhs, &act.apply(h, &phi).unwrap()) < 1e-14, "{tag}: equivariant under {h:?}");
        }
        let mats: Vec<DMatrix<f64>> = sub.elements.iter().map(|&h| linear(dim, |x| act.apply(h, x).unwrap())).collect();
        let fix = fixed_point_projector(&mats);
        assert!((&lin - &fix).abs().max() < 1e-12, "{tag}: image = fixed points");
        let trace_mean = mats.iter().map(|a| a.trace()).sum::<f64>() / mats.len() as f64;
        assert!((lin.trace() - want as f64).abs() < 1e-12, "{tag}: dim Fix {} != {want}", lin.trace());
        assert!((trace_mean - want as f64).abs() < 1e-12, "{tag}: (1/|G|) Σ tr A_g = {trace_mean}");
    }
}

#[test]
fn dih4_projection_of_four_planar_vectors_has_the_dimensions_of_section_k3() {
    // Order of subgroups(): H4, H2, H1, K0..K3, H2,0, H2,1, H1,0 (§K.3: 8; 4 (K_i, H₂); 2; 1).
    check_projections(&planar_vectors(4, 1), &[8, 4, 2, 4, 4, 4, 4, 2, 2, 1]);
    check_projections(&planar_vectors(4, 2), &[16, 8, 4, 8, 8, 8, 8, 4, 4, 2]);
}

#[test]
fn dih2_projection_of_the_rig_design_and_of_promp_weights_has_the_dimensions_of_section_k7_k8() {
    // H2 = {e}, H1, K0, K1, Dih2.
    check_projections(&design(), &[14, 7, 8, 7, 4]);
    check_projections(&promp_action(5, &tilted_plane()), &[30, 15, 20, 15, 10]);
    for n in [3, 6] {
        let subs = subgroups(&dih(n));
        let act = planar_vectors(n, 1);
        let dims: Vec<usize> = subs
            .iter()
            .map(|s| {
                let p = Projection::new(&act, s).unwrap();
                linear(act.dim(), |x| p.apply(x).unwrap()).trace().round() as usize
            })
            .collect();
        check_projections(&act, &dims);
    }
}

#[test]
fn a_pseudo_scalar_changes_sign_under_a_reflection_and_a_scalar_is_averaged() {
    let act = design();
    let g = dih(2);
    let mut theta = vec![0.0; act.dim()];
    theta[6] = 0.3; // arm 1's roll γ
    theta[4] = 0.8; // arm 1's height z
    let s1 = act.apply(Element::reflection(1), &theta).unwrap();
    assert_eq!((s1[13], s1[11], s1[6]), (-0.3, 0.8, 0.0));
    let k1 = Projection::new(&act, &by_name(&g, "K1").unwrap()).unwrap().apply(&theta).unwrap();
    assert_eq!((k1[4], k1[11], k1[6], k1[13]), (0.4, 0.4, 0.15, -0.15));
}

#[test]
fn middle_points_keep_fix_g_scale_the_rest_by_mu_and_equal_the_seeds_lambda_form() {
    let act = promp_action(4, &tilted_plane());
    let g = dih(2);
    let all = subgroups(&g);
    let (e, k1, full) = (&all[0], &all[3], &all[4]);
    let mut rng = Rng::new(5);
    let theta = random(&mut rng, act.dim());
    for (lower, upper) in [(e, k1), (k1, full)] {
        let (pl, pu) = (Projection::new(&act, lower).unwrap(), Projection::new(&act, upper).unwrap());
        let lam0 = lower.order() as f64 / upper.order() as f64;
        let rest: Vec<Element> = upper.elements.iter().copied().filter(|&h| !lower.contains(h)).collect();
        for mu in [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0] {
            let f = MiddlePoint::new(&act, lower, upper, mu).unwrap();
            let out = f.apply(&theta).unwrap();
            // Seed eq. 4: λ φ_G + (1 − λ) φ_{G′∖G}, λ = λ₀ + μ(1 − λ₀).
            let lam = lam0 + mu * (1.0 - lam0);
            let phi_g = pl.apply(&theta).unwrap();
            let mut seed = vec![0.0; theta.len()];
            for &h in &rest {
                act.accumulate(h, &theta, (1.0 - lam) / rest.len() as f64, &mut seed);
            }
            seed.iter_mut().zip(&phi_g).for_each(|(s, p)| *s += lam * p);
            assert!(max_diff(&out, &seed) < 1e-14, "{}<{} mu {mu}", lower.name(), upper.name());
            // Thm. A.1: the output is G-symmetric; G′-symmetric inputs are unchanged.
            for &h in &lower.elements {
                assert!(max_diff(&act.apply(h, &out).unwrap(), &out) < 1e-14);
            }
            let sym = pu.apply(&theta).unwrap();
            assert!(max_diff(&f.apply(&sym).unwrap(), &sym) < 1e-14);
            // Spectrum of the linear part: 1 on Fix G′, μ on Fix G ⊖ Fix G′, 0 elsewhere.
            let lin = linear(act.dim(), |x| f.apply(x).unwrap());
            let mut ev: Vec<f64> = lin.symmetric_eigen().eigenvalues.iter().copied().collect();
            ev.sort_by(f64::total_cmp);
            let (d_lo, d_hi) = (
                linear(act.dim(), |x| pl.apply(x).unwrap()).trace().round() as usize,
                linear(act.dim(), |x| pu.apply(x).unwrap()).trace().round() as usize,
            );
            let mut want = vec![0.0; act.dim() - d_lo];
            want.extend(std::iter::repeat_n(mu, d_lo - d_hi));
            want.extend(std::iter::repeat_n(1.0, d_hi));
            want.sort_by(f64::total_cmp);
            assert!(max_diff(&ev, &want) < 1e-12, "spectrum {ev:?}");
        }
    }
    assert!(MiddlePoint::new(&act, full, k1, 0.5).unwrap_err().to_string().contains("H1,0 is not a subgroup of K1"));
    assert!(MiddlePoint::new(&act, e, k1, 1.5).unwrap_err().to_string().contains("mu = 1.5"));
    // μ = 1 is exactly the identity (Double Learning, §K.7), μ = 0 exactly φ_{K₁}.
    assert_eq!(MiddlePoint::new(&act, e, k1, 1.0).unwrap().apply(&theta).unwrap(), theta);
    let pk1 = Projection::new(&act, k1).unwrap().apply(&theta).unwrap();
    assert_eq!(MiddlePoint::new(&act, e, k1, 0.0).unwrap().apply(&theta).unwrap(), pk1);
}

#[test]
fn phi_k1_on_two_arms_promp_weights_is_the_section_h2_symmetrisation() {
    let plane = tilted_plane();
    let m = 6;
    let act = promp_action(m, &plane);
    let basis = Basis::with_default_width(m).unwrap();
    let sym = Symmetriser::new(
        basis,
        SymmetriseOptions { n_times: 100, ridge: 0.0, method: SymmetrisationMethod::Propagate, base_change: None },
    )
    .unwrap();
    let mut rng = Rng::new(9);
    let theta: Vec<f64> = random(&mut rng, act.dim()).iter().map(|v| 0.1 * v).collect();
    let (w1, w2) = theta.split_at(3 * m);
    // s₁ on one point is the §H.2 plane reflection Hx + L.
    let (a, b) = act.point_map(Element::reflection(1));
    for i in 0..m {
        let p = Vector3::new(w1[i], w1[m + i], w1[2 * m + i]);
        assert!((a * p + b - plane.reflect_point(&p).unwrap()).abs().max() < 1e-15);
    }
    let k1 = by_name(act.group(), "K1").unwrap();
    let out = Projection::new(&act, &k1).unwrap().apply(&theta).unwrap();
    // W₁' = ½(W₁ + H W₂ + L1ᵀ) and W₂' = H W₁' + L1ᵀ, the reflections by §H.3's A⁺(mirrored A w).
    let w2_mirrored = sym.weights(w2, &plane).unwrap();
    let w1p: Vec<f64> = w1.iter().zip(&w2_mirrored).map(|(x, y)| 0.5 * (x + y)).collect();
    let w2p = sym.weights(&w1p, &plane).unwrap();
    // Measured 1.4e-14 on arm 2 (A⁺ of the 100-point grid reproduces the affine map to round-off of
    // its conditioning).
    let (e1, e2) = (max_diff(&out[..3 * m], &w1p), max_diff(&out[3 * m..], &w2p));
    assert!(e1 < 1e-13 && e2 < 1e-13, "{e1:e} / {e2:e}");
}

#[test]
fn bad_inputs_name_the_variable() {
    let act = promp_action(3, &tilted_plane());
    let err = act.apply(Element::IDENTITY, &[0.0; 5]).unwrap_err().to_string();
    assert!(err.contains("5 entries, 18 expected"), "{err}");
    let mut theta = vec![0.0; 18];
    theta[2] = f64::NAN;
    assert!(act.apply(Element::IDENTITY, &theta).unwrap_err().to_string().contains("parameter 2 = NaN"));
    assert!(act.apply(Element::rotation(2), &[0.0; 18]).unwrap_err().to_string().contains("k = 2 >= n = 2"));
    let vertical = Surface::plane(Vector3::z(), 0.0).unwrap();
    assert!(RigFrame::from_plane(&vertical, Vector3::zeros()).unwrap_err().to_string().contains("vertical"));
}
