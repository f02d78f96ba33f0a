//! Brute-force areas (exploratory).
#![cfg(feature = "step")]
use surfaces::step::{import, parse, ImportOptions};
use surfaces::Surface;
#[test]
#[ignore]
fn brute() {
    let file = std::env::var("BF_FILE").unwrap();
    let text = String::from_utf8_lossy(&std::fs::read(&file).unwrap()).into_owned();
    let imp = import(&parse(&text).unwrap(), "f", &ImportOptions::default()).unwrap();
    let n: usize = std::env::var("BF_N")
        .map(|s| s.parse().unwrap())
        .unwrap_or(1000);
    for (k, f) in imp.model.faces().iter().enumerate() {
        let t = &imp.surface_types[k];
        if t.contains("PLANE") && std::env::var("BF_ALL").is_err() {
            continue;
        }
        let Some(b) = f.boundary() else { continue };
        let (bu, bv) = b.uv_box();
        let (hu, hv) = ((bu[1] - bu[0]) / n as f64, (bv[1] - bv[0]) / n as f64);
        let mut a = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (bu[0] + hu * (i as f64 + 0.5), bv[0] + hv * (j as f64 + 0.5));
                if b.contains(u, v) {
                    let sd = f.surface().domain();
                    let w = |t: f64, i: surfaces::Interval, per: bool| {
                        if per {
                            i.min + (t - i.min).rem_euclid(i.length())
                        } else {
                            t
                        }
                    };
                    let d = f
                        .surface()
                        .derivatives(w(u, sd.u, sd.periodic_u), w(v, sd.v, sd.periodic_v));
                    a += d.du.cross(&d.dv).norm() * hu * hv;
                }
            }
        }
        println!(
            "{k} {} {t} green {:.9} brute {:.9} rel {:.2e}",
            f.id(),
            imp.areas[k],
            a,
            (imp.areas[k] - a) / a
        );
    }
}
#[test]
#[ignore]
fn dump() {
    let file = std::env::var("BF_FILE").unwrap();
    let k: usize = std::env::var("BF_FACE").unwrap().parse().unwrap();
    let text = String::from_utf8_lossy(&std::fs::read(&file).unwrap()).into_owned();
    let imp = import(&parse(&text).unwrap(), "f", &ImportOptions::default()).unwrap();
    let f = &imp.model.faces()[k];
    println!("domain {:?}", f.domain());
    for l in &f.boundary().unwrap().loops {
        println!("loop outer {} n {}", l.outer, l.uv.len());
        for p in &l.uv {
            println!("P {} {}", p[0], p[1]);
        }
    }
}
#[test]
#[ignore]
fn samples() {
    let file = std::env::var("BF_FILE").unwrap();
    let id = std::env::var("BF_ID").unwrap();
    let text = String::from_utf8_lossy(&std::fs::read(&file).unwrap()).into_owned();
    let imp = import(&parse(&text).unwrap(), "f", &ImportOptions::default()).unwrap();
    let (k, f) = imp
        .model
        .faces()
        .iter()
        .enumerate()
        .find(|(_, f)| f.id() == id)
        .unwrap();
    println!("index {k}");
    let b = f.boundary().unwrap();
    let (bu, bv) = b.uv_box();
    let n = 60;
    let sd = f.surface().domain();
    let w = |t: f64, i: surfaces::Interval, per: bool| {
        if per {
            i.min + (t - i.min).rem_euclid(i.length())
        } else {
            t
        }
    };
    for i in 0..n {
        for j in 0..n {
            let (u, v) = (
                bu[0] + (bu[1] - bu[0]) * (i as f64 + 0.5) / n as f64,
                bv[0] + (bv[1] - bv[0]) * (j as f64 + 0.5) / n as f64,
            );
            if b.contains(u, v) {
                let p = f.point(w(u, sd.u, sd.periodic_u), w(v, sd.v, sd.periodic_v));
                println!("S {} {} {}", p.x, p.y, p.z);
            }
        }
    }
}
