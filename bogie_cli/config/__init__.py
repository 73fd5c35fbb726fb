"""bogie_cli.config"""
