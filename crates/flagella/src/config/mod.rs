//! Typed, validated TOML configuration.
