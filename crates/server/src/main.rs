use clap::Parser;
use morphspace_server::config::{Cli, Command, LogFormat};

#[tokio::main]
async fn main() {
    let cli = Cli::parse();
    let Command::Serve(config) = cli.command;
    let filter = tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| {
        let quiet = morphspace_server::store::sqlite::QUIET_LOGS;
        tracing_subscriber::EnvFilter::new(format!("info,{quiet}"))
    });
    // Logs go to standard output. Colour codes only where that is a
    // terminal (and NO_COLOR is unset): a log file or a collector would
    // keep them as noise.
    let colour = std::io::IsTerminal::is_terminal(&std::io::stdout())
        && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(colour);
    match config.log_format {
        LogFormat::Json => builder.json().init(),
        LogFormat::Text => builder.init(),
    }
    let server = match morphspace_server::start(config).await {
        Ok(s) => s,
        Err(e) => {
            tracing::error!(error = %e, "could not start");
            std::process::exit(1);
        }
    };
    server.run_until_signal().await;
}
