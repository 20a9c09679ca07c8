use std::hint::black_box;
fn main() {
    let which = std::env::args().nth(1).unwrap();
    let n: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/");
    let g512 = grid::movingai::load_map(format!("{root}data/movingai/random512-10-0.map")).unwrap();
    let u = grid::Map::load(format!("{root}maps/ch2-u-shape.toml")).unwrap();
    let fine = grid::GridGeometry::new(grid::Point::new(-0.5, -0.5), 0.05, 1000, 2000).unwrap();
    for _ in 0..n {
        match which.as_str() {
            "edt512" => {
                black_box(grid::DistanceField::new(black_box(&g512)));
            }
            "poly" => {
                let mut g = grid::OccupancyGrid::new(fine, grid::CellState::Free).unwrap();
                black_box(g.rasterise(u.obstacles(), 2.0).unwrap());
            }
            "none" => {}
            _ => panic!(),
        }
    }
}
