// Placeholder until the FMI layer lands: the model description drives code generation here.
fn main() {}
