"""bogie_cli.post"""
