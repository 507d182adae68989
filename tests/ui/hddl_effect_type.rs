// A `forall` effect over a type the domain does not declare: an error at the type.
htn::hddl_domain!("hddl/effect_type.hddl");

fn main() {}
