//! Global localization (placeholder)
