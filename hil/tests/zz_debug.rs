use hil::sim::{SimOptions, simulate};
use hil::sink::{Recorded, Sink};
struct S { id: u32, from: f64 }
impl Sink for S {
    fn record(&mut self, t: f64, item: Recorded<'_>) {
        if t < self.from { return; }
        match item {
            Recorded::Truth { id, sample } if id == self.id => {
                if (t * 10.0).round() as i64 % 10 == 0 { println!("{t:.1} truth {:?} v {:?}", sample.position, sample.velocity) }
            }
            Recorded::State { id, sample } if id == self.id => {
                if (t * 10.0).round() as i64 % 10 == 0 { println!("{t:.1} state {:?}", sample.position) }
            }
            Recorded::Status { id, status, .. } if id == self.id => println!("{t:.1} status {:?}", status.mode),
            Recorded::Command { id, command } if id == self.id => if (t * 4.0).round() as i64 % 4 == 0 { println!("{t:.1} cmd {:?}", command.velocity) },
            _ => {}
        }
    }
}
#[test]
fn dbg() {
    let path = std::env::var("DBG_SCENARIO").unwrap();
    let id: u32 = std::env::var("DBG_ID").unwrap().parse().unwrap();
    let from: f64 = std::env::var("DBG_FROM").unwrap_or("0".into()).parse().unwrap();
    let s = scenario::load(std::path::Path::new(&path)).unwrap();
    let sum = simulate(&s, &SimOptions::default(), &mut S { id, from }).unwrap();
    println!("{}", sum.verdict());
}
