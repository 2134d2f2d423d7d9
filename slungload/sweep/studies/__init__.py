"""The built-in studies (TOML specs), read by :func:`slungload.sweep.load_study`."""
