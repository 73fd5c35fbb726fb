"""bogie_cli.track"""
