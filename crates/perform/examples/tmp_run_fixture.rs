fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scenario = perform::Scenario::load(&args[1]).unwrap();
    let fast = args.get(3).is_some_and(|a| a == "--fast");
    let set = perform::run(&scenario, &perform::RunOptions { seed: None, fast }).unwrap();
    perform::report::write_outputs(&scenario, &set, std::path::Path::new(&args[2]), true).unwrap();
}
