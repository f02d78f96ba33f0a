//! F quantiles against published table values (upper 5% and 1% points, two decimals as
//! printed in standard tables, e.g. NIST/SEMATECH e-Handbook §1.3.6.7.3).

use tolerance::quantiles::f_critical;

#[test]
fn f_quantiles_match_published_tables() {
    let table = [
        // (ε, d1, d2, printed value)
        (0.05, 1.0, 10.0, 4.96),
        (0.01, 1.0, 10.0, 10.04),
        (0.05, 2.0, 20.0, 3.49),
        (0.01, 2.0, 20.0, 5.85),
        (0.05, 5.0, 10.0, 3.33),
        (0.01, 5.0, 10.0, 5.64),
        (0.05, 10.0, 10.0, 2.98),
        (0.01, 10.0, 10.0, 4.85),
        (0.05, 6.0, 60.0, 2.25),
        (0.01, 6.0, 60.0, 3.12),
        (0.05, 60.0, 60.0, 1.53),
        (0.01, 60.0, 60.0, 1.84),
    ];
    for (eps, d1, d2, printed) in table {
        let f = f_critical(eps, d1, d2).unwrap();
        assert!(
            (f - printed).abs() <= 0.0051,
            "F_{eps}({d1}, {d2}) = {f}, table {printed}"
        );
    }
}

#[test]
fn bad_quantile_requests_are_errors() {
    assert!(f_critical(0.0, 3.0, 10.0).is_err());
    assert!(f_critical(1.0, 3.0, 10.0).is_err());
    assert!(f_critical(f64::NAN, 3.0, 10.0).is_err());
    assert!(f_critical(0.01, 0.0, 10.0).is_err());
    assert!(f_critical(0.01, 3.0, 0.0).is_err());
}
