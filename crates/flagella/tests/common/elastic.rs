//! A straight elastic rod at rest, shared by the contact tests.

use flagella::elastic::dynamics::RodState;
use flagella::elastic::{ElasticRod, RodConfiguration, RodMaterial};
use flagella::Vec3;

/// A straight rod of `length` centred on `centre` along the unit `axis`, `segments` equal
/// edges, material director `director` on the first edge, at rest (zero velocity) at `t = 0`.
pub fn straight_rod(
    centre: Vec3,
    axis: Vec3,
    length: f64,
    segments: usize,
    director: Vec3,
    material: RodMaterial,
) -> (ElasticRod, RodState) {
    let nodes: Vec<Vec3> = (0..=segments)
        .map(|i| centre + axis * (length * (i as f64 / segments as f64 - 0.5)))
        .collect();
    let config = RodConfiguration::from_nodes(&nodes, Some(director));
    let rod = ElasticRod::new(material, &config, 0.0).unwrap();
    let state = RodState {
        velocity: vec![0.0; rod.dof()],
        config,
        time: 0.0,
    };
    (rod, state)
}
