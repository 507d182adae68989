// An HDDL mistake is a compile error naming the file, line and column.
htn::hddl_domain!("hddl/wrong_type.hddl");

fn main() {}
