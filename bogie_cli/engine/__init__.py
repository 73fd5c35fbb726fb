"""bogie_cli.engine"""
