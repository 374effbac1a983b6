// `sqlx::migrate!` embeds the migrations at compile time, and cargo does
// not know it read them: without this, a new migration file is not built
// in until some source file changes.
fn main() {
    println!("cargo:rerun-if-changed=../../migrations");
}
