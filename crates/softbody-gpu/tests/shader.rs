//! The step shader parses and validates as WGSL with naga (the compiler inside wgpu), with no GPU
//! at hand: a broken shader fails here on any machine, not only where an adapter runs it.
#![allow(clippy::unwrap_used)]

#[test]
fn the_step_shader_is_valid_wgsl_with_every_entry_point() {
    // The module wgpu compiles: the step and the physical stages after it.
    let source = &softbody_gpu::shader_source();
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| {
        panic!("{}", e.emit_to_string(source));
    });
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    validator
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    let entries: Vec<&str> = module
        .entry_points
        .iter()
        .map(|e| e.name.as_str())
        .collect();
    for name in [
        "release_step",
        "continuous_step",
        "quadratic_step",
        "bodies_step",
        "zero",
        "seed",
        "plan_step",
        "physical_predict",
        "physical_fit",
        "physical_goals",
        "physical_turn",
        "physical_pull",
        "physical_respond",
        "physical_finish",
        "region_moments",
        "region_box",
        "region_fit",
    ] {
        assert!(entries.contains(&name), "{name} missing from {entries:?}");
    }
}
